// The limits every commanded motion is planned and checked against.
#pragma once

namespace lindelta {

struct MotionLimits {
  double max_velocity = 1.0;      // per-slider speed [m/s]
  double max_acceleration = 30.0; // per-slider acceleration [m/s²]
  double max_torque = 2.0;        // per-motor torque of any commanded path [N·m]
  double approach_speed = 0.05;   // platform speed of the move to a path's start [m/s]
};

// Throws std::invalid_argument unless every limit is finite and > 0.
void validate(const MotionLimits& limits);

}  // namespace lindelta
