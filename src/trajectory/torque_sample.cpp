#include "lindelta/trajectory/torque_sample.hpp"

#include "lindelta/model/dynamics.hpp"

namespace lindelta {

Status evaluate(const Robot& robot, Data& data, const TrajectoryPoint& pt, TorqueSample& out) noexcept {
  out.ref = pt;
  const Status st = inverse_dynamics(robot, data, pt.p, pt.v, pt.a);
  if (st != Status::Ok) return st;
  velocity_term(robot, data);
  gravity_term(robot, data);
  out.d = data.d;
  out.d_dot = data.d_dot;
  out.d_ddot = data.d_ddot;
  out.tau = data.tau;
  // M d̈ without forming M (this runs several times per control cycle):
  // τ = M d̈ + c + G + τ_f + τ_ext, so the difference is M d̈ to round-off.
  out.tau_inertia = data.tau - data.c - data.G - data.tau_friction - data.tau_external;
  out.tau_velocity = data.c;
  out.tau_gravity = data.G;
  return Status::Ok;
}

}  // namespace lindelta
