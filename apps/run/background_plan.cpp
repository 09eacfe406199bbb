#include "background_plan.hpp"

#include <pthread.h>
#include <sched.h>

#include <csignal>

namespace lindelta::run::detail {

BackgroundPlan::BackgroundPlan(Job job) {
  thread_ = std::thread([this, job = std::move(job)] {
    // Signals are the control thread's to see; and planning is no real-time work.
    sigset_t all;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, nullptr);
    sched_param normal{};
    pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
    try {
      motion_ = std::make_unique<Motion>(job([this] { return cancel_.load(std::memory_order_relaxed); }));
    } catch (...) {
      error_ = std::current_exception();
    }
    done_.store(true, std::memory_order_release);
  });
}

BackgroundPlan::~BackgroundPlan() {
  cancel();
  if (thread_.joinable()) thread_.join();
}

std::unique_ptr<Motion> BackgroundPlan::take() {
  if (thread_.joinable()) thread_.join();
  if (error_) std::rethrow_exception(error_);
  return std::move(motion_);
}

}  // namespace lindelta::run::detail
