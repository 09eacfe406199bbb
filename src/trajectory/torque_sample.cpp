#include "lindelta/trajectory/torque_sample.hpp"

#include "lindelta/model/dynamics.hpp"

namespace lindelta {

Status evaluate(const Robot& robot, Data& data, const TrajectoryPoint& pt, TorqueSample& out) noexcept {
  out.ref = pt;
  const Status st = inverse_dynamics(robot, data, pt.p, pt.v, pt.a);
  if (st != Status::Ok) return st;
  joint_terms(robot, data);
  out.d = data.d;
  out.d_dot = data.d_dot;
  out.d_ddot = data.d_ddot;
  out.tau = data.tau;
  out.tau_inertia = data.M * data.d_ddot;
  out.tau_velocity = data.c;
  out.tau_gravity = data.G;
  return Status::Ok;
}

}  // namespace lindelta
