#include "lindelta/control/control_law.hpp"

#include <cmath>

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

}  // namespace lindelta
