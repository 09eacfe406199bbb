// The limits every commanded motion is planned and checked against: the
// config's `limits:` (config/lindelta.yaml), the move planner's and the motion
// check's. One type for all of them.
#pragma once
#include "lindelta/model/types.hpp"

namespace lindelta {

struct MotionLimits {
  // [N·m] per motor, for any commanded path (the config's limits.torque, at
  // most each axis' max_torque: what the cycle clamps to).
  Vec3 max_torque = Vec3::Constant(1.91);
  double max_velocity = 1.0;       // per-slider speed [m/s]
  double max_acceleration = 30.0;  // per-slider acceleration [m/s²]
  double approach_speed = 0.05;    // platform speed of the move to a path's start [m/s]
};

// Throws std::invalid_argument naming the first limit that is not finite and > 0.
void validate(const MotionLimits& limits);

// The same limits `margin` (a fraction, e.g. 0.005) further inside.
MotionLimits inside(const MotionLimits& limits, double margin) noexcept;

}  // namespace lindelta
