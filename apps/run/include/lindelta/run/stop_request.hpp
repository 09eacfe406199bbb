// An operator's request to stop the run, as a signal handler leaves it: the
// first signal's number and how many arrived. Lock-free atomics only, so
// request() is async-signal-safe; the run polls it in every phase.
#pragma once
#include <atomic>

namespace lindelta::run {

struct StopRequest {
  std::atomic<int> signal{0};  // the first request's signal number (-1: not a signal), 0: none
  std::atomic<int> count{0};   // requests so far
  std::atomic<bool> flag{false};  // any request (canopen::Master::set_cancel watches it)

  void request(int signal_number) noexcept {
    int none = 0;
    signal.compare_exchange_strong(none, signal_number);
    count.fetch_add(1);
    flag.store(true);
  }
  bool requested() const noexcept { return signal.load(std::memory_order_relaxed) != 0; }
};
static_assert(std::atomic<int>::is_always_lock_free, "a signal handler may only touch lock-free atomics");

// "SIGINT", "SIGTERM", "SIGHUP", "SIGQUIT", "signal N", or "stop request" for -1.
const char* signal_name(int signal_number) noexcept;

}  // namespace lindelta::run
