// One evaluated sample of a platform path: slider motion and the motor torque
// split τ = M d̈ + c + G (the paper's inertia / velocity / gravity terms).
#pragma once
#include "lindelta/model/data.hpp"
#include "lindelta/model/robot.hpp"
#include "lindelta/trajectory/paper_trajectory.hpp"

namespace lindelta {

struct TorqueSample {
  TrajectoryPoint ref;
  Vec3 d = Vec3::Zero(), d_dot = Vec3::Zero(), d_ddot = Vec3::Zero();
  Vec3 tau = Vec3::Zero();          // total (includes friction and external force, if any)
  Vec3 tau_inertia = Vec3::Zero();  // M(d) d̈
  Vec3 tau_velocity = Vec3::Zero(); // c(d, ḋ)
  Vec3 tau_gravity = Vec3::Zero();  // G(d)
};

// kinematics + inverse dynamics + joint-space split (c and G in `data`; M is
// not formed: call mass_matrix for it). noexcept, allocation-free.
Status evaluate(const Robot& robot, Data& data, const TrajectoryPoint& pt, TorqueSample& out) noexcept;

}  // namespace lindelta
