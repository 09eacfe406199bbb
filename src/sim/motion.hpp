// The drive's mechanics: what torque it applies to its motor now, from the
// state of its power stage and mode. CSP: its own position loop (PD with
// velocity feedforward) on the target linearly interpolated over the
// interpolation period, plus the torque offset; CST: the target torque;
// braking: a stop; clamped to the maximum torque. The plant (or the built-in
// motor) closes the loop through set_feedback().
#pragma once
#include <cstdint>

#include "lindelta/sim/drive.hpp"

namespace lindelta::sim::detail {

struct MotorCommand {
  enum class Kind : std::uint8_t { Off, Position, Torque, Brake };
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
  void start_interpolation(std::int32_t target) noexcept;
  // At SYNC, with the new target: the next segment starts where the
  // reference is now (while `enabled`), else at the target.
  void sync(std::int32_t target, bool enabled, double period) noexcept;
  double target_counts() const noexcept { return cur_target_; }

  // The torque for the next dt (advances the interpolation by dt).
  double torque(double dt, const MotorCommand& c) noexcept;

  // The built-in single-inertia motor (DriveParams' inertia and friction):
  // one explicit step of h under the drive's torque tau and a load torque.
  void integrate(double tau, double load, double h, const DriveParams& p) noexcept;

 private:
  double inertia_, kp_, kd_, rad_per_count_;
  double angle_ = 0, velocity_ = 0, measured_ = 0, applied_ = 0;
  double prev_target_ = 0, cur_target_ = 0, t_sync_ = 0;  // [counts], [s]
};

}  // namespace lindelta::sim::detail
