#include "lindelta/control/control_law.hpp"

#include <cmath>
#include <numbers>

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"

namespace lindelta {

bool clamp_torque(Vec3& tau, const Vec3& tau_max) noexcept {
  const Vec3 clamped = tau.cwiseMax(-tau_max).cwiseMin(tau_max);
  const bool any = clamped != tau;
  tau = clamped;
  return any;
}

Status computed_torque(const Robot& robot, Data& data, const TorqueSample& ref, const Vec3& d,
                       const Vec3& d_dot, const ControlGains& gains, const Vec3& tau_max, Vec3& tau,
                       bool* clamped) noexcept {
  tau.setZero();
  const Status st = joint_state(robot, data, d, d_dot);
  // Out of travel or a small margin is a reason to stop the motion, not to
  // stop controlling: the law needs only a state (d, ḋ) with a finite J⁻¹.
  if (st == Status::NonFinite || st == Status::Inconsistent || !data.Jinv.allFinite()) return st;
  joint_terms(robot, data);
  const Vec3 e = ref.d - d, edot = ref.d_dot - d_dot;
  const Vec3 v = ref.d_ddot + gains.kd.cwiseProduct(edot) + gains.kp.cwiseProduct(e);
  tau = data.M * v + data.c + data.G + friction_torque(robot, d_dot);
  const bool c = clamp_torque(tau, tau_max);
  if (clamped) *clamped = c;
  return st;
}

Vec3 csp_feedforward(const TorqueSample& ref, const Vec3& tau_max, bool* clamped) noexcept {
  Vec3 tau = ref.tau;
  const bool c = clamp_torque(tau, tau_max);
  if (clamped) *clamped = c;
  return tau;
}

VelocityEstimator::VelocityEstimator(double dt, double bandwidth_hz) noexcept : dt_(dt) {
  // Triple pole at ω_n: loop gains K1 = 3ω_n, K2 = 3ω_n², K3 = ω_n³, discretised
  // as α = K1 dt, β = K2 dt², γ = K3 dt³ / 2. The discrete tracker is stable only
  // for ω_n dt well below 1 (β < 4 − 2α): the bandwidth is capped at ω_n dt = 0.3.
  const double wn = 2.0 * std::numbers::pi * bandwidth_hz, x = std::min(wn * dt, 0.3);
  alpha_ = 3.0 * x;
  beta_ = 3.0 * x * x;
  gamma_ = 0.5 * x * x * x;
}

void VelocityEstimator::reset(const Vec3& d, const Vec3& d_dot) noexcept {
  d_ = d;
  v_ = d_dot;
  a_.setZero();
}

void VelocityEstimator::update(const Vec3& d_measured) noexcept {
  const Vec3 predicted = d_ + v_ * dt_ + a_ * (0.5 * dt_ * dt_);
  const Vec3 r = d_measured - predicted;
  d_ = predicted + alpha_ * r;
  v_ += a_ * dt_ + (beta_ / dt_) * r;
  a_ += (2.0 * gamma_ / (dt_ * dt_)) * r;
}

}  // namespace lindelta
