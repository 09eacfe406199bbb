#include "outbox.hpp"

#include <algorithm>

namespace lindelta::serve::detail {

Outbox::Outbox(OutboxLimits limits, std::shared_ptr<OutboxCounters> counters, std::function<void()> kick,
               std::function<void(const std::string&)> abort)
    : limits_(limits), counters_(std::move(counters)), kick_(std::move(kick)), abort_(std::move(abort)) {}

bool Outbox::push(Text text, Clock::time_point now) {
  Then then;
  {
    std::lock_guard lock(mu_);
    if (sealed_ || closed_) return false;
    then = enqueue(std::move(text), false, now);
  }
  act(then, "it does not read what it is sent");
  return then != Then::abort;
}

void Outbox::offer(std::size_t topic, bool sampled, const Text& text, Clock::time_point now) {
  Then then;
  {
    std::lock_guard lock(mu_);
    if (sealed_ || closed_ || std::find(topics_.begin(), topics_.end(), topic) == topics_.end()) return;
    if (sampled && !due(topic, now)) return;
    then = enqueue(text, sampled, now);
  }
  if (then != Then::abort) counters_->notifications.fetch_add(1, std::memory_order_relaxed);
  act(then, "it does not read its notifications");
}

Outbox::Then Outbox::enqueue(Text text, bool sampled, Clock::time_point now) {
  if (writing_ && now - write_since_ > limits_.stall) {
    closed_ = true;
    return Then::abort;
  }
  if (sampled && samples_ >= limits_.max_samples) drop_oldest_sample();
  if (bytes_ + text->size() > limits_.max_bytes) {
    if (sampled) {
      ++dropped_;
      counters_->dropped.fetch_add(1, std::memory_order_relaxed);
      return Then::nothing;
    }
    closed_ = true;
    return Then::abort;
  }
  bytes_ += text->size();
  samples_ += sampled ? 1 : 0;
  queue_.push_back({std::move(text), sampled});
  if (writing_) return Then::nothing;
  writing_ = true;
  write_since_ = now;
  return Then::kick;
}

void Outbox::drop_oldest_sample() {
  const auto it = std::find_if(queue_.begin(), queue_.end(), [](const Item& i) { return i.sampled; });
  if (it == queue_.end()) return;
  bytes_ -= it->text->size();
  --samples_;
  queue_.erase(it);
  ++dropped_;
  counters_->dropped.fetch_add(1, std::memory_order_relaxed);
}

// A sample is due a quarter period early (publishers jitter), and the next
// one a period after the due time, so a 250 Hz topic subscribed at 250 Hz
// passes every sample. A publisher stalled by a loaded machine publishes the
// samples it owes in a burst; those catch up the missed periods of the last
// 100 ms (at least two periods), so the rate holds without an unbounded burst.
bool Outbox::due(std::size_t topic, Clock::time_point now) {
  if (period_ <= Clock::duration::zero()) return true;
  Clock::time_point& next = next_due_[topic];
  if (next == Clock::time_point{}) {  // the first since subscribing
    next = now + period_;
    return true;
  }
  if (now < next - period_ / 4) return false;
  const Clock::duration window = std::max<Clock::duration>(2 * period_, std::chrono::milliseconds(100));
  next = std::max(next + period_, now - window);
  return true;
}

void Outbox::act(Then then, const char* why) {
  if (then == Then::kick) {
    kick_();
  } else if (then == Then::abort) {
    counters_->aborted.fetch_add(1, std::memory_order_relaxed);
    abort_(why);
  }
}

void Outbox::subscribe(std::vector<std::size_t> topics, double rate_hz) {
  std::lock_guard lock(mu_);
  topics_ = std::move(topics);
  std::size_t n = 0;
  for (std::size_t t : topics_) n = std::max(n, t + 1);
  next_due_.assign(n, Clock::time_point{});
  period_ = rate_hz > 0 ? std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz))
                        : Clock::duration::zero();
}

std::vector<std::size_t> Outbox::topics() const {
  std::lock_guard lock(mu_);
  return topics_;
}

double Outbox::rate() const {
  std::lock_guard lock(mu_);
  return period_ > Clock::duration::zero() ? 1.0 / std::chrono::duration<double>(period_).count() : 0.0;
}

Text Outbox::next(Clock::time_point now) {
  std::lock_guard lock(mu_);
  if (queue_.empty() || closed_) {
    writing_ = false;
    return nullptr;
  }
  Item item = std::move(queue_.front());
  queue_.pop_front();
  bytes_ -= item.text->size();
  samples_ -= item.sampled ? 1 : 0;
  write_since_ = now;
  return std::move(item.text);
}

void Outbox::seal() {
  std::lock_guard lock(mu_);
  sealed_ = true;
}

bool Outbox::sealed() const {
  std::lock_guard lock(mu_);
  return sealed_;
}

void Outbox::close() {
  std::lock_guard lock(mu_);
  closed_ = true;
  queue_.clear();
  bytes_ = samples_ = 0;
}

bool Outbox::closed() const {
  std::lock_guard lock(mu_);
  return closed_;
}

bool Outbox::writing() const {
  std::lock_guard lock(mu_);
  return writing_;
}

std::uint64_t Outbox::dropped() const {
  std::lock_guard lock(mu_);
  return dropped_;
}

std::size_t Outbox::queued() const {
  std::lock_guard lock(mu_);
  return queue_.size();
}

}  // namespace lindelta::serve::detail
