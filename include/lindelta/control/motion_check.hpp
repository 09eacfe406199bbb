// Before anything moves: plan the approach and stop around a path (any
// Trajectory) and check every sample of the whole commanded motion against the
// robot and the limits (the shared per-sample check, trajectory/limit_check.hpp).
// Set-up path (allocates, throws MotionError).
#pragma once
#include <concepts>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "lindelta/model/robot.hpp"
#include "lindelta/trajectory/limit_check.hpp"
#include "lindelta/trajectory/limits.hpp"
#include "lindelta/trajectory/motion.hpp"
#include "lindelta/error.hpp"

namespace lindelta {

struct MotionViolation {
  double t = 0;       // motion time [s] (0 = start of the approach)
  LimitKind kind = LimitKind::Model;  // what is violated: a limit (more time helps) or the model (it does not)
  int chain = -1;     // 0..2, or -1
  std::string what;   // "outside rail travel (chain 1: ...)", "slider 2 speed 1.2 m/s > limit 1 m/s", ...
  std::string segment;  // "approach", "entry", "path", "stop"; "path: move 2 (...)" for a path with parts
  std::string message() const;
};

class MotionError : public Error {
 public:
  explicit MotionError(const MotionViolation& v) : Error(ErrorKind::Motion, v.message()), violation(v) {}
  LimitKind kind() const noexcept { return violation.kind; }
  MotionViolation violation;
};

// Planning and checking may take long (a tiny approach speed is millions of
// samples): they poll `cancel` every few thousand samples and throw
// PlanCancelled once it returns true. Empty: never cancelled.
using PlanCancel = std::function<bool()>;
class PlanCancelled : public Error {
 public:
  PlanCancelled() : Error(ErrorKind::Cancelled, "planning cancelled") {}
};

// Samples t = k / rate over [0, duration()] (a Motion, or any trajectory the
// cycle is to follow) and returns the first violation of reachability, rail
// travel, singularity margins, slider speed and acceleration, or motor torque.
// A repeating trajectory (Trajectory::repetition) is checked over its first
// period for all of them when the period is a whole number of samples.
std::optional<MotionViolation> check_motion(const Robot& robot, const Trajectory& motion, double rate,
                                            const MotionLimits& limits, const PlanCancel& cancel = {});

// From rest at `start` (e.g. FK of the measured sliders) through `path` (over
// `duration`; < 0: its own) to rest: the approach lasts long enough for
// limits.approach_speed, the entry ramp at least 0.5 s, and the stop is the
// shortest within every limit. A path starting at rest gets no entry ramp, one
// starting at `start` no approach, one ending at rest no stop.
// Throws MotionError naming the time, chain and limit when no such motion exists.
Motion plan_motion(const Robot& robot, const Vec3& start, std::shared_ptr<const Trajectory> path, double duration,
                   double rate, const MotionLimits& limits, const PlanCancel& cancel = {});

// The same for a path held by value (copied into the motion).
template <std::derived_from<Trajectory> Path>
Motion plan_motion(const Robot& robot, const Vec3& start, const Path& path, double duration, double rate,
                   const MotionLimits& limits, const PlanCancel& cancel = {}) {
  return plan_motion(robot, start, std::make_shared<const Path>(path), duration, rate, limits, cancel);
}

}  // namespace lindelta
