#include "lindelta/trajectory/limit_check.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace lindelta {

const char* to_string(LimitKind k) noexcept {
  switch (k) {
    case LimitKind::None: return "none";
    case LimitKind::Model: return "model";
    case LimitKind::Torque: return "torque";
    case LimitKind::Velocity: return "slider speed";
    case LimitKind::Acceleration: return "slider acceleration";
    case LimitKind::Jerk: return "jerk";
    case LimitKind::Duration: return "duration";
  }
  return "unknown";
}

SampleChecker::SampleChecker(const Robot& robot, const MotionLimits& limits, double rate, double jerk_limit) noexcept
    : robot_(&robot), limits_(limits), rate_(rate), jerk_(jerk_limit) {}

void SampleChecker::consider(LimitKind kind, int axis, double value, double limit) noexcept {
  const double r = std::abs(value) / limit;
  if (r > last_.ratio || last_.kind == LimitKind::None) last_ = {kind, axis, r, std::abs(value), limit, Status::Ok};
}

const LimitCheck& SampleChecker::check(const TrajectoryPoint& pt, bool follows) noexcept {
  last_ = LimitCheck{};
  const Status st = evaluate(*robot_, data_, pt, s_);
  if (st != Status::Ok) {
    last_ = {LimitKind::Model, data_.chain, std::numeric_limits<double>::infinity(), 0, 0, st};
    have_prev_ = false;
    return last_;
  }
  for (int i = 0; i < 3; ++i) {
    consider(LimitKind::Torque, i, s_.tau[i], limits_.max_torque[i]);
    consider(LimitKind::Velocity, i, s_.d_dot[i], limits_.max_velocity);
    consider(LimitKind::Acceleration, i, s_.d_ddot[i], limits_.max_acceleration);
  }
  if (jerk_ > 0 && follows && have_prev_) {
    for (int i = 0; i < 3; ++i) consider(LimitKind::Jerk, i, (s_.d_ddot[i] - prev_dd_[i]) * rate_, jerk_);
    consider(LimitKind::Jerk, -1, (pt.a - prev_a_).norm() * rate_, jerk_);
  }
  prev_a_ = pt.a;
  prev_dd_ = s_.d_ddot;
  have_prev_ = true;
  return last_;
}

std::string SampleChecker::describe() const {
  const LimitCheck& c = last_;
  const char* rel = c.exceeded() ? ">" : "<=";
  const int n = c.axis + 1;
  switch (c.kind) {
    case LimitKind::None: return "within every limit";
    case LimitKind::Torque: return fmt::format("motor {} torque {:.4f} N·m {} limit {:.4g} N·m", n, c.value, rel, c.limit);
    case LimitKind::Velocity: return fmt::format("slider {} speed {:.4f} m/s {} limit {:.4g} m/s", n, c.value, rel, c.limit);
    case LimitKind::Acceleration:
      return fmt::format("slider {} acceleration {:.3f} m/s² {} limit {:.4g} m/s²", n, c.value, rel, c.limit);
    case LimitKind::Jerk:
      return c.axis < 0 ? fmt::format("platform jerk {:.0f} m/s³ {} limit {:.4g} m/s³", c.value, rel, c.limit)
                        : fmt::format("slider {} jerk {:.0f} m/s³ {} limit {:.4g} m/s³", n, c.value, rel, c.limit);
    case LimitKind::Duration: return "too long to sample";
    case LimitKind::Model: break;
  }
  std::string what(to_string(c.status));
  const std::string chain = c.axis >= 0 ? fmt::format("chain {}: ", n) : "";
  if (c.status == Status::Singular)
    return what + fmt::format(" ({}min e·s = {:.3f}, limit {}; |det Jx| = {:.4f}, limit {})", chain,
                              data_.margins.min_transmission, robot_->singular.min_transmission, data_.margins.det_Jx,
                              robot_->singular.min_det_Jx);
  if (c.axis < 0) return what;
  const auto k = static_cast<std::size_t>(c.axis);
  if (c.status == Status::OutOfTravel)
    return what + fmt::format(" ({}d = {:.4f} m, travel [{}, {}] m)", chain, data_.d[c.axis], robot_->chain[k].d_min,
                              robot_->chain[k].d_max);
  return what + fmt::format(" (chain {})", n);
}

}  // namespace lindelta
