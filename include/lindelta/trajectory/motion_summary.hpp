// What `lindelta_ctrl plan` tells about a planned motion: its duration, per
// motor the peak torque against its limit, and which limit governs how much
// of the time; and the time-scaling curves (speed along the path beside the
// largest speed the limits allow there) for the plot, as TOPP-RA draws them.
// Offline (allocates, throws).
#pragma once
#include <optional>
#include <string>

#include "lindelta/model/robot.hpp"
#include "lindelta/trajectory/moves.hpp"

namespace lindelta {

struct MotionSummary {
  double duration = 0;
  Vec3 peak_tau = Vec3::Zero();     // max |τ_i| [N·m]
  double peak_speed = 0;            // max_i |ḋ_i| [m/s]
  double peak_acceleration = 0;     // max_i |d̈_i| [m/s²]
  // Shares of the samples whose nearest limit (within 1 % of it) is a motor
  // torque, a slider speed or a slider acceleration, and of those at none
  // (a jerk-limited profile's ramps, dwells, the stops).
  double share_torque = 0, share_speed = 0, share_acceleration = 0, share_none = 0;
};

// Samples every 1/rate s with the exact model. Throws std::runtime_error
// naming the time if a sample cannot be evaluated.
MotionSummary summarize_motion(const Robot& robot, const Trajectory& motion, const MotionLimits& limits,
                               double rate);
// Several lines; `cycles` > 0 adds the cycle time and cycles per minute.
std::string format_motion_summary(const MotionSummary& s, const MotionLimits& limits, int cycles = 0);

// One row per grid point of every rest-to-rest segment of the plan:
// segment, s (along the segment), t, the planned ṡ, the largest ṡ the limits
// allow there (the maximum velocity curve) and the slider-speed bound alone.
// Throws io::WriteError naming the file.
void write_scaling_csv(const std::string& file, const Robot& robot, const MovePlan& plan,
                       const MotionLimits& limits);

}  // namespace lindelta
