#include "lindelta/can/inproc_bus.hpp"

#include <stdexcept>

namespace lindelta::can {

InProcEndpoint::InProcEndpoint(InProcBus& hub, std::string name, std::size_t capacity)
    : hub_(&hub), name_(std::move(name)), ring_(capacity) {}

SendStatus InProcEndpoint::send(const Frame& f) noexcept {
  if (fail_sends_ > 0) {
    --fail_sends_;
    return SendStatus::BufferFull;
  }
  if (f.error || f.len > 8) return SendStatus::Error;
  ++sent_;
  hub_->broadcast(*this, f);
  return SendStatus::Ok;
}

bool InProcEndpoint::deliver(const Frame& f) noexcept {
  if (count_ == ring_.size()) {
    ++dropped_;
    return false;
  }
  Frame& slot = ring_[(head_ + count_) % ring_.size()];
  slot = f;
  if (slot.timestamp.count() == 0) slot.timestamp = hub_->now();
  ++count_;
  return true;
}

RecvStatus InProcEndpoint::receive(Frame& out, Nanos timeout) noexcept {
  const Nanos deadline = hub_->now() + timeout;
  for (;;) {
    if (count_ > 0) {
      out = ring_[head_];
      head_ = (head_ + 1) % ring_.size();
      --count_;
      return RecvStatus::Ok;
    }
    if (hub_->now() >= deadline) return RecvStatus::Timeout;
    hub_->run_idle();
    if (count_ > 0) continue;
    const Nanos left = deadline - hub_->now();
    hub_->advance(left < hub_->idle_step_ ? left : hub_->idle_step_);
  }
}

Nanos InProcEndpoint::now() const noexcept { return hub_->now(); }

InProcBus::InProcBus(std::size_t queue_capacity, Nanos idle_step)
    : capacity_(queue_capacity), idle_step_(idle_step) {
  if (queue_capacity == 0) throw std::invalid_argument("InProcBus: queue capacity must be > 0");
  if (idle_step.count() <= 0) throw std::invalid_argument("InProcBus: idle step must be > 0");
}

InProcEndpoint& InProcBus::endpoint(std::string name) {
  endpoints_.push_back(std::unique_ptr<InProcEndpoint>(new InProcEndpoint(*this, std::move(name), capacity_)));
  return *endpoints_.back();
}

void InProcBus::broadcast(const InProcEndpoint& from, const Frame& f) noexcept {
  Frame g = f;
  g.timestamp = now_;
  for (auto& e : endpoints_)
    if (e.get() != &from) e->deliver(g);
}

void InProcBus::run_idle() noexcept {
  if (!idle_ || in_idle_) return;
  in_idle_ = true;
  idle_();  // the hook is the test's or the simulation's; it must not throw
  in_idle_ = false;
}

}  // namespace lindelta::can
