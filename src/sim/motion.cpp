#include "motion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lindelta::sim::detail {

Motion::Motion(const DriveParams& p) noexcept
    : inertia_(p.inertia),
      rad_per_count_(2 * std::numbers::pi / p.counts_per_rev),
      still_velocity_(p.profile.standstill_velocity),
      still_time_(p.profile.standstill_time),
      still_for_(p.profile.standstill_time) {  // at rest since before power-on
  const double wn = 2 * std::numbers::pi * p.bandwidth;
  kp_ = p.inertia * wn * wn;
  kd_ = 2 * p.damping * p.inertia * wn;
  // The stop and hold loop (PID): J s³ + kd s² + kp s + ki = J (s + ωn)³.
  hold_kp_ = 3 * p.inertia * wn * wn;
  hold_kd_ = 3 * p.inertia * wn;
  hold_ki_ = p.inertia * wn * wn * wn;
}

void Motion::set_feedback(double angle, double velocity, double measured_torque) noexcept {
  angle_ = angle;
  velocity_ = velocity;
  measured_ = measured_torque;
}

void Motion::start_interpolation(double target) noexcept {
  prev_target_ = cur_target_ = target;
  t_sync_ = 0;
  stopping_ = false;
}

void Motion::sync(double target, bool enabled, double period) noexcept {
  const double here = prev_target_ + std::min(2.0, t_sync_ / period) * (cur_target_ - prev_target_);
  prev_target_ = enabled ? here : target;
  cur_target_ = target;
  t_sync_ = 0;
  period_ = period;
}

double Motion::demand_counts() const noexcept {
  return period_ > 0 ? prev_target_ + std::min(2.0, t_sync_ / period_) * (cur_target_ - prev_target_) : cur_target_;
}

void Motion::start_stop(double decel) noexcept {
  stopping_ = true;
  w_ref_ = std::fabs(velocity_) < still_velocity_ ? 0.0 : velocity_;  // at rest already: hold
  th_ref_ = angle_;
  decel_ = decel;
  integral_ = applied_ - inertia_ * accel_;
}

void Motion::start_velocity(double w, double accel) noexcept {
  stopping_ = false;
  w_ref_ = std::fabs(velocity_) < still_velocity_ ? 0.0 : velocity_;
  th_ref_ = angle_;
  w_target_ = w;
  accel_v_ = accel;
  integral_ = applied_ - inertia_ * accel_;
  // Leaving a hard stop: the torque wound up against it is released, not kept
  // as a load (it would leave no reserve to turn away from the stop).
  if (integral_ * (w - w_ref_) < 0) integral_ = 0;
}

void Motion::clamp_angle(double lo, double hi) noexcept {
  if (angle_ < lo) {
    angle_ = lo;
    velocity_ = std::max(0.0, velocity_);
  } else if (angle_ > hi) {
    angle_ = hi;
    velocity_ = std::min(0.0, velocity_);
  }
}

bool Motion::stopped() const noexcept {
  return stopping_ && w_ref_ == 0 && std::fabs(velocity_) < still_velocity_ && still_for_ >= still_time_;
}

double Motion::stop_torque(double dt, double limit) noexcept {
  // The ramp never asks for more deceleration than the torque left beyond the
  // load (the integral's estimate of it) can give: the reference stays one
  // the motor can follow, and nothing winds up.
  const double reserve = std::max(0.0, 0.9 * (limit - std::fabs(integral_)) / inertia_);
  const double a = decel_ > 0 ? std::min(decel_, reserve) : reserve;
  const double dw = a * dt;
  const double w0 = w_ref_;
  w_ref_ = std::fabs(w_ref_) <= dw ? 0.0 : w_ref_ - std::copysign(dw, w_ref_);
  th_ref_ += 0.5 * (w0 + w_ref_) * dt;
  const double e = th_ref_ - angle_;
  // With the ramp's own deceleration fed forward (J α_ref), as a drive's
  // profile generator does: the loop only corrects.
  const double tau = hold_kp_ * e + hold_kd_ * (w_ref_ - velocity_) + integral_ + inertia_ * (w_ref_ - w0) / dt;
  if (w_ref_ == 0 && std::fabs(tau) < limit) integral_ += hold_ki_ * e * dt;  // holding, not at the limit
  return tau;
}

// The stop's loop on a reference ramping to w_target_ instead of zero.
double Motion::velocity_torque(double dt, double limit) noexcept {
  const double reserve = std::max(0.0, 0.9 * (limit - std::fabs(integral_)) / inertia_);
  const double dw = std::min(accel_v_, reserve) * dt;
  const double w0 = w_ref_;
  w_ref_ = std::fabs(w_target_ - w_ref_) <= dw ? w_target_ : w_ref_ + std::copysign(dw, w_target_ - w_ref_);
  th_ref_ += 0.5 * (w0 + w_ref_) * dt;
  const double e = th_ref_ - angle_;
  const double tau = hold_kp_ * e + hold_kd_ * (w_ref_ - velocity_) + integral_ + inertia_ * (w_ref_ - w0) / dt;
  if (w_ref_ == w_target_ && std::fabs(tau) < limit) integral_ += hold_ki_ * e * dt;
  return tau;
}

double Motion::torque(double dt, const MotorCommand& c) noexcept {
  if (dt > 0) accel_ = (velocity_ - last_velocity_) / dt;
  last_velocity_ = velocity_;
  still_for_ = std::fabs(velocity_) < still_velocity_ ? still_for_ + dt : 0;
  double tau = 0;
  switch (c.kind) {
    case MotorCommand::Kind::Off: break;
    case MotorCommand::Kind::Stop: tau = stop_torque(dt, c.limit); break;
    case MotorCommand::Kind::Velocity: tau = velocity_torque(dt, c.limit); break;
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

void Motion::integrate(double tau, double load, double h, bool held, const DriveParams& p) noexcept {
  measured_ = tau;
  if (held) {  // the brake holds whatever the torque
    velocity_ = 0;
    return;
  }
  const double friction = p.coulomb * std::tanh(velocity_ / 0.05) + p.viscous * velocity_;
  const double v0 = velocity_;
  velocity_ += (tau - friction + load) / p.inertia * h;
  angle_ += 0.5 * (v0 + velocity_) * h;  // exact for the torque held over h
}

}  // namespace lindelta::sim::detail
