// Before anything moves: plan the approach and stop around a path and check
// every sample of the whole commanded motion against the robot and the limits.
// Set-up path (allocates, throws MotionError).
#pragma once
#include <optional>
#include <stdexcept>
#include <string>

#include "lindelta/control/limits.hpp"
#include "lindelta/trajectory/motion.hpp"
#include "lindelta/model/robot.hpp"

namespace lindelta {

struct MotionViolation {
  double t = 0;      // motion time [s] (0 = start of the approach)
  int chain = -1;    // 0..2, or -1
  std::string what;  // "outside rail travel", "slider speed 1.2 m/s > limit 1 m/s", ...
  std::string segment;  // "approach", "entry", "path", "stop"
  std::string message() const;
};

class MotionError : public std::runtime_error {
 public:
  explicit MotionError(const MotionViolation& v) : std::runtime_error(v.message()), violation(v) {}
  MotionViolation violation;
};

// Samples the motion at `rate` and returns the first violation of reachability,
// rail travel, singularity margins, slider speed and acceleration, or motor torque.
std::optional<MotionViolation> check_motion(const Robot& robot, const Motion& motion, double rate,
                                            const MotionLimits& limits, const Vec3& tau_max);

// From rest at `start` (e.g. FK of the measured sliders) through `path` (over
// `duration`) to rest: the approach lasts long enough for limits.approach_speed,
// the entry ramp at least 0.5 s, and the stop is the shortest within every limit.
// Throws MotionError naming the time, chain and limit when no such motion exists.
Motion plan_motion(const Robot& robot, const Vec3& start, const SpiralPath& path, double duration,
                   double rate, const MotionLimits& limits, const Vec3& tau_max);

}  // namespace lindelta
