#include "lindelta/rt/periodic.hpp"

#include <cerrno>
#include <ctime>

namespace lindelta::rt {

std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void PeriodicClock::start(std::int64_t t0_ns) noexcept {
  pending_ = t0_ns;
  next_ = t0_ns;
}

std::int64_t PeriodicClock::wait() noexcept {
  next_ = pending_;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(next_ / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(next_ % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  const std::int64_t now = monotonic_ns();
  const std::int64_t late = now > next_ ? now - next_ : 0;
  pending_ = next_ + period_;
  if (now >= pending_) {  // missed at least one whole period: skip, don't burst
    const std::int64_t missed = (now - next_) / period_;
    overruns_ += static_cast<std::uint64_t>(missed);
    pending_ = next_ + (missed + 1) * period_;
  }
  return late;
}

}  // namespace lindelta::rt
