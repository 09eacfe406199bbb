// The drive's mechanics: what torque it applies to its motor now.
//   Position (CSP): its own position loop (PD with velocity feedforward) on
//     the target linearly interpolated over the interpolation period, plus the
//     torque offset 0x60B2;
//   Torque (CST): the target torque;
//   Stop: a velocity ramp from the speed the stop began at down to zero at a
//     given deceleration (fed forward), then holding the position reached,
//     under a PID loop whose integral starts at the load torque when the stop
//     began (applied torque less inertia × acceleration: gravity is carried
//     from the first instant, not sagged into) and integrates only once the
//     ramp is done (an inertia the drive misjudges is not wound into it);
//   Velocity (homing): the same loop on a reference whose speed ramps to a
//     target speed at a given acceleration (a profile generator's);
//   Off: none.
// Clamped to the maximum torque. The plant (or the built-in motor) closes the
// loop through set_feedback().
#pragma once
#include <cstdint>

#include "lindelta/sim/drive.hpp"

namespace lindelta::sim::detail {

struct MotorCommand {
  enum class Kind : std::uint8_t { Off, Position, Torque, Stop, Velocity };
  Kind kind = Kind::Off;
  double period = 1e-3;  // [s] interpolation period (Position)
  double torque = 0;     // [N·m] torque offset (Position) or target torque (Torque)
  double limit = 0;      // [N·m] maximum torque
};

class Motion {
 public:
  explicit Motion(const DriveParams& p) noexcept;

  void set_feedback(double angle, double velocity, double measured_torque) noexcept;
  double angle() const noexcept { return angle_; }
  double velocity() const noexcept { return velocity_; }
  double measured_torque() const noexcept { return measured_; }
  double applied() const noexcept { return applied_; }
  double counts() const noexcept { return angle_ / rad_per_count_; }
  double rad_per_count() const noexcept { return rad_per_count_; }

  // Entering Operation enabled: the interpolation starts at the target.
  void start_interpolation(double target) noexcept;
  // At SYNC, with the new target: the next segment starts where the
  // reference is now (while `enabled`), else at the target.
  void sync(double target, bool enabled, double period) noexcept;
  double target_counts() const noexcept { return cur_target_; }
  // The position demand now: the target interpolated over the period (what a
  // drive's following-error check compares with, not the period's end target).
  double demand_counts() const noexcept;

  // A stop from now on at `decel` [rad/s²] (0 or more than the torque allows:
  // as fast as the torque allows); Stop commands follow it.
  void start_stop(double decel) noexcept;
  bool stopping() const noexcept { return stopping_; }  // since start_stop(), until start_interpolation()
  // Stopping, the ramp has reached zero and the motor has turned slower than
  // DriveParams::standstill_velocity for standstill_time (as seen by torque()).
  bool stopped() const noexcept;
  // Velocity commands from now on: from the speed it turns at, ramping to
  // `w` [rad/s] at `accel` [rad/s²] (homing's search and approach).
  void start_velocity(double w, double accel) noexcept;

  // The built-in motor's mechanical ends: the angle held within [lo, hi].
  void clamp_angle(double lo, double hi) noexcept;

  // The torque for the next dt (advances the interpolation or the ramp by dt).
  double torque(double dt, const MotorCommand& c) noexcept;

  // The built-in single-inertia motor (DriveParams' inertia and friction):
  // one explicit step of h under torque tau and a load torque; `held`: the
  // holding brake locks it.
  void integrate(double tau, double load, double h, bool held, const DriveParams& p) noexcept;

 private:
  double stop_torque(double dt, double limit) noexcept;
  double velocity_torque(double dt, double limit) noexcept;

  double inertia_, kp_, kd_, hold_kp_, hold_kd_, hold_ki_, rad_per_count_, still_velocity_, still_time_;
  double angle_ = 0, velocity_ = 0, measured_ = 0, applied_ = 0;
  double last_velocity_ = 0, accel_ = 0;  // acceleration seen between two torque() calls
  double prev_target_ = 0, cur_target_ = 0, t_sync_ = 0, period_ = 0;  // [counts], [s]
  // Stop: reference speed and angle, deceleration, integral term [N·m].
  bool stopping_ = false;
  double w_ref_ = 0, th_ref_ = 0, decel_ = 0, integral_ = 0, still_for_ = 0;
  double w_target_ = 0, accel_v_ = 0;  // Velocity
};

}  // namespace lindelta::sim::detail
