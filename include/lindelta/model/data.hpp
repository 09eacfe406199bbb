// The caller-owned workspace: every intermediate result of one evaluation.
// Allocate one per thread at set-up; the algorithms only write into it.
#pragma once
#include <array>
#include <limits>

#include "lindelta/model/types.hpp"

namespace lindelta {

struct Margins {
  double min_transmission = 0;  // min_i e_i·s_i
  int min_transmission_chain = -1;
  double det_Jx = 0;            // |det J_x|
};

struct Data {
  // Configuration (inverse_kinematics / forward_kinematics, jacobian).
  Vec3 P = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec3 d = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  std::array<Vec3, 3> e{};  // link unit vectors, F_i → B_i
  Vec3 es = Vec3::Zero();   // e_i·s_i = diagonal of J_d
  Mat3 Jx = Mat3::Zero();   // rows e_iᵀ
  Mat3 J = Mat3::Zero();    // ḋ = J ẋ
  Mat3 Jinv = Mat3::Zero();
  Margins margins;

  // Velocity (velocity).
  Vec3 P_dot = Vec3::Zero(), d_dot = Vec3::Zero();
  std::array<Vec3, 3> w{};  // link angular velocities
  Vec3 u = Vec3::Zero();    // centripetal part of d̈: d̈ = J ẍ + u

  // Acceleration (acceleration).
  Vec3 P_ddot = Vec3::Zero(), d_ddot = Vec3::Zero();
  std::array<Vec3, 3> wd{};  // link angular accelerations

  // Dynamics (inverse_dynamics, joint_terms).
  Vec3 tau = Vec3::Zero();  // total motor torque
  Vec3 tau_friction = Vec3::Zero(), tau_external = Vec3::Zero();
  std::array<Mat3, 3> Jv{};  // link COM velocity Jacobians: v_ci = J_vi ẋ (mass_matrix fills them)
  std::array<Mat3, 3> Jw{};  // link angular velocity Jacobians: ω_i = J_ωi ẋ (mass_matrix fills them)
  Mat3 Lambda = Mat3::Zero();  // platform-space inertia
  Mat3 M = Mat3::Zero();       // joint-space inertia: τ = M d̈ + c + G (+ friction, external)
  Vec3 c = Vec3::Zero(), G = Vec3::Zero();

  int chain = -1;  // chain at fault for the last non-Ok status, or -1
};

}  // namespace lindelta
