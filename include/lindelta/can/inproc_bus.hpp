// The in-process bus: any number of endpoints on one virtual wire, fully
// deterministic and single-thread usable. A frame sent by one endpoint is
// queued (fixed-capacity ring, preallocated) for every other endpoint and
// delivered on its next receive/poll. Time is virtual: a blocking receive on an
// empty queue runs the hub's idle hook (typically: let the simulated drives
// process their frames) and advances the clock in small steps until a frame
// arrives or the timeout passes, so set-up code that waits for answers works
// in one thread and timeouts take no real time. Fault injection: failed sends
// (ENOBUFS) and frames delivered straight into one endpoint's queue.
#pragma once
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "lindelta/can/bus.hpp"

namespace lindelta::can {

class InProcBus;

class InProcEndpoint final : public Bus {
 public:
  SendStatus send(const Frame& f) noexcept override;
  RecvStatus receive(Frame& out, Nanos timeout) noexcept override;
  Nanos now() const noexcept override;
  const char* name() const noexcept override { return name_.c_str(); }

  // Puts a frame in this endpoint's own queue (e.g. an error frame).
  bool deliver(const Frame& f) noexcept;
  // The next n sends fail with SendStatus::BufferFull.
  void fail_next_sends(int n) noexcept { fail_sends_ = n; }
  std::size_t queued() const noexcept { return count_; }
  std::size_t dropped() const noexcept { return dropped_; }  // lost to a full queue
  std::size_t sent() const noexcept { return sent_; }

 private:
  friend class InProcBus;
  InProcEndpoint(InProcBus& hub, std::string name, std::size_t capacity);
  InProcBus* hub_;
  std::string name_;
  std::vector<Frame> ring_;
  std::size_t head_ = 0, count_ = 0, dropped_ = 0, sent_ = 0;
  int fail_sends_ = 0;
};

class InProcBus {
 public:
  explicit InProcBus(std::size_t queue_capacity = 4096, Nanos idle_step = std::chrono::microseconds(100));
  // Set-up only (allocates); the reference stays valid for the hub's life.
  InProcEndpoint& endpoint(std::string name);

  Nanos now() const noexcept { return now_; }
  void advance(Nanos dt) noexcept { now_ += dt; }
  void set_time(Nanos t) noexcept { now_ = t; }
  // Called by a blocking receive that finds its queue empty.
  void set_idle(std::function<void()> idle) { idle_ = std::move(idle); }

 private:
  friend class InProcEndpoint;
  void broadcast(const InProcEndpoint& from, const Frame& f) noexcept;
  void run_idle() noexcept;
  std::size_t capacity_;
  Nanos idle_step_;
  Nanos now_{0};
  std::function<void()> idle_;
  bool in_idle_ = false;
  std::vector<std::unique_ptr<InProcEndpoint>> endpoints_;
};

}  // namespace lindelta::can
