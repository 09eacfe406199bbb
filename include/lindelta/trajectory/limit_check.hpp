// Every sample of a commanded motion against the robot and the limits: the one
// per-sample check the move planner (plan_moves), the motion check
// (check_motion) and the tests share. A sample is evaluated with the exact
// model and its nearest limit reported (the largest |value| / limit; above 1
// it is exceeded). With a jerk limit, the jerk of each slider and of the
// platform is the difference of consecutive samples' accelerations times the
// rate: what the sampled command itself does, not what a planner meant.
// check() is noexcept and allocation-free; describe() is for messages.
#pragma once
#include <cstdint>
#include <string>

#include "lindelta/model/data.hpp"
#include "lindelta/model/robot.hpp"
#include "lindelta/trajectory/limits.hpp"
#include "lindelta/trajectory/torque_sample.hpp"

namespace lindelta {

enum class LimitKind : std::uint8_t {
  None,          // nothing to report (a sample at rest with no load)
  Model,         // the model cannot take it: unreachable, outside travel, singular, not finite
  Torque,        // a motor torque
  Velocity,      // a slider speed
  Acceleration,  // a slider acceleration
  Jerk,          // a slider's or the platform's jerk
  Duration,      // a span too long to sample (not finite, or more than 1e10 samples)
};
const char* to_string(LimitKind k) noexcept;  // "model", "torque", "slider speed", ...

// Whether taking longer can cure a violation of this kind (a limit), or nothing
// can (the model: no time scaling brings an unreachable point into reach).
constexpr bool is_limit(LimitKind k) noexcept { return k != LimitKind::None && k != LimitKind::Model && k != LimitKind::Duration;
}

struct LimitCheck {
  LimitKind kind = LimitKind::None;  // the nearest limit at this sample
  int axis = -1;     // motor or slider 0..2; the platform's jerk: -1; Model: the chain at fault or -1
  double ratio = 0;  // |value| / limit (infinite for Model)
  double value = 0, limit = 0;
  Status status = Status::Ok;
  bool exceeded() const noexcept { return ratio > 1.0; }
};

class SampleChecker {
 public:
  // jerk_limit > 0 [m/s³] checks the jerk too, from samples 1 / rate apart.
  SampleChecker(const Robot& robot, const MotionLimits& limits, double rate, double jerk_limit = 0) noexcept;
  // `follows`: `pt` comes one period after the previously checked sample
  // (false: no jerk for this one; it starts a new run of samples).
  const LimitCheck& check(const TrajectoryPoint& pt, bool follows = true) noexcept;
  const LimitCheck& last() const noexcept { return last_; }
  const TorqueSample& sample() const noexcept { return s_; }
  const Data& data() const noexcept { return data_; }
  // The last check in words: "slider 2 speed 1.2345 m/s > limit 1 m/s",
  // "platform jerk 2104 m/s³ > limit 2000 m/s³", "outside rail travel (chain
  // 1: d = 0.3012 m, travel [0, 0.3] m)".
  std::string describe() const;

 private:
  void consider(LimitKind kind, int axis, double value, double limit) noexcept;
  const Robot* robot_;
  MotionLimits limits_;
  double rate_, jerk_;
  Data data_;
  TorqueSample s_;
  LimitCheck last_;
  Vec3 prev_a_ = Vec3::Zero(), prev_dd_ = Vec3::Zero();
  bool have_prev_ = false;
};

}  // namespace lindelta
