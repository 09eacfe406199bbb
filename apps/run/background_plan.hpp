// Planning and checking the motion on a worker thread (normal scheduling),
// so the control thread keeps the bus alive (PDOs, the master's heartbeat) and
// keeps watching faults and signals while it runs; cancel() makes the planner
// throw PlanCancelled at its next poll.
#pragma once
#include <atomic>
#include <exception>
#include <functional>
#include <memory>
#include <thread>

#include "lindelta/control/motion_check.hpp"

namespace lindelta::run::detail {

class BackgroundPlan {
 public:
  using Job = std::function<Motion(const PlanCancel& cancel)>;
  explicit BackgroundPlan(Job job);
  ~BackgroundPlan();  // cancels and joins
  BackgroundPlan(const BackgroundPlan&) = delete;
  BackgroundPlan& operator=(const BackgroundPlan&) = delete;

  bool done() const noexcept { return done_.load(std::memory_order_acquire); }
  void cancel() noexcept { cancel_.store(true, std::memory_order_relaxed); }
  // Waits for the job; returns its motion or rethrows what it threw.
  std::unique_ptr<Motion> take();

 private:
  std::atomic<bool> done_{false}, cancel_{false};
  std::unique_ptr<Motion> motion_;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace lindelta::run::detail
