// Following-error supervision for the modes where the drive does not watch it
// itself (CST: the drive only applies torque). The same rule a CiA 402 drive
// applies in CSP with 0x6065 / 0x6066: |d_ref − d| above the window for longer
// than the time is a following error. noexcept, allocation-free.
#pragma once
#include <array>

#include "lindelta/model/types.hpp"

namespace lindelta {

struct FollowingErrorLimit {
  double window = 0.004;  // [m] |d_ref − d| per slider (≈ a CiA 402 drive's default 0x6065 here)
  double time = 0.01;     // [s] the error may exceed the window this long (0x6066)
};

class FollowingErrorMonitor {
 public:
  FollowingErrorMonitor(const FollowingErrorLimit& limit, double period) noexcept;
  // One cycle's reference and measured slider positions. Returns the first axis
  // (0..2) whose error has stayed above the window for longer than the time, or -1.
  int update(const Vec3& d_ref, const Vec3& d) noexcept;
  void reset() noexcept { over_ = {0, 0, 0}; }
  double error(int axis) const noexcept { return error_[static_cast<std::size_t>(axis)]; }  // last |e| [m]
  int cycles_over(int axis) const noexcept { return over_[static_cast<std::size_t>(axis)]; }
  int limit_cycles() const noexcept { return limit_cycles_; }
  const FollowingErrorLimit& limit() const noexcept { return limit_; }

 private:
  FollowingErrorLimit limit_;
  int limit_cycles_;
  std::array<int, 3> over_{0, 0, 0};
  std::array<double, 3> error_{0, 0, 0};
};

}  // namespace lindelta
