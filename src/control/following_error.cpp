#include "lindelta/control/following_error.hpp"

#include <cmath>

namespace lindelta {

FollowingErrorMonitor::FollowingErrorMonitor(const FollowingErrorLimit& limit, double period) noexcept
    : limit_(limit), limit_cycles_(static_cast<int>(std::floor(limit.time / period + 1e-9))) {}

int FollowingErrorMonitor::update(const Vec3& d_ref, const Vec3& d) noexcept {
  int first = -1;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double e = std::abs(d_ref[i] - d[i]);
    error_[k] = e;
    // A NaN error is never "within the window".
    over_[k] = (e <= limit_.window) ? 0 : over_[k] + 1;
    if (over_[k] > limit_cycles_ && first < 0) first = i;
  }
  return first;
}

}  // namespace lindelta
