// A fixed-rate loop's clock: wake-ups at absolute times t0 + k·period
// (clock_nanosleep TIMER_ABSTIME on CLOCK_MONOTONIC), so a late cycle never
// stretches the next one. wait() returns how late the wake-up was.
#pragma once
#include <cstdint>

namespace lindelta::rt {

std::int64_t monotonic_ns() noexcept;

class PeriodicClock {
 public:
  explicit PeriodicClock(std::int64_t period_ns) noexcept : period_(period_ns) {}
  void start(std::int64_t t0_ns) noexcept;           // first deadline = t0
  // Sleeps until the next deadline; returns the wake-up latency [ns] (≥ 0).
  // A deadline already passed by more than a period counts as an overrun and
  // the schedule skips ahead (no burst of catch-up cycles).
  std::int64_t wait() noexcept;
  std::int64_t deadline() const noexcept { return next_; }  // of the cycle just woken
  std::uint64_t overruns() const noexcept { return overruns_; }
  std::int64_t period() const noexcept { return period_; }

 private:
  std::int64_t period_;
  std::int64_t next_ = 0;
  std::int64_t pending_ = 0;
  std::uint64_t overruns_ = 0;
};

}  // namespace lindelta::rt
