#include "motion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lindelta::sim::detail {

Motion::Motion(const DriveParams& p) noexcept
    : inertia_(p.inertia), rad_per_count_(2 * std::numbers::pi / p.counts_per_rev) {
  const double wn = 2 * std::numbers::pi * p.bandwidth;
  kp_ = p.inertia * wn * wn;
  kd_ = 2 * p.damping * p.inertia * wn;
}

void Motion::set_feedback(double angle, double velocity, double measured_torque) noexcept {
  angle_ = angle;
  velocity_ = velocity;
  measured_ = measured_torque;
}

void Motion::start_interpolation(std::int32_t target) noexcept {
  prev_target_ = cur_target_ = target;
  t_sync_ = 0;
}

void Motion::sync(std::int32_t target, bool enabled, double period) noexcept {
  const double here = prev_target_ + std::min(2.0, t_sync_ / period) * (cur_target_ - prev_target_);
  prev_target_ = enabled ? here : target;
  cur_target_ = target;
  t_sync_ = 0;
}

double Motion::torque(double dt, const MotorCommand& c) noexcept {
  double tau = 0;
  switch (c.kind) {
    case MotorCommand::Kind::Off: break;
    case MotorCommand::Kind::Brake:
      tau = -velocity_ * inertia_ / 0.005;  // stop with a 5 ms time constant, saturating at the limit
      break;
    case MotorCommand::Kind::Torque: tau = c.torque; break;
    case MotorCommand::Kind::Position: {
      t_sync_ += dt;
      // Linear interpolation to the target over one period, extrapolated (at
      // most one more period) if the next SYNC is late: the reference
      // velocity never drops to zero between two setpoints.
      const double a = std::min(2.0, t_sync_ / c.period);
      const double ref = (prev_target_ + a * (cur_target_ - prev_target_)) * rad_per_count_;
      const double wref = (cur_target_ - prev_target_) / c.period * rad_per_count_;
      tau = kp_ * (ref - angle_) + kd_ * (wref - velocity_) + c.torque;
      break;
    }
  }
  applied_ = std::clamp(tau, -c.limit, c.limit);
  return applied_;
}

void Motion::integrate(double tau, double load, double h, const DriveParams& p) noexcept {
  const double friction = p.coulomb * std::tanh(velocity_ / 0.05) + p.viscous * velocity_;
  velocity_ += (tau - friction + load) / p.inertia * h;
  angle_ += velocity_ * h;
  measured_ = tau;
}

}  // namespace lindelta::sim::detail
