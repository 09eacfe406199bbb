// The caller-owned workspace: every intermediate result of one evaluation.
// Allocate one per thread at set-up; the algorithms only write into it.
// Equations and conventions: docs/model.md.
#pragma once
#include <array>
#include <cstdint>
#include <limits>

#include "lindelta/model/types.hpp"

namespace lindelta {

struct Margins {
  double min_transmission = 0;  // min_i e_i·s_i
  int min_transmission_chain = -1;
  double det_Jx = 0;            // |det J_x|
};

// The steps an evaluation goes through, each needing the ones before it:
// position (inverse_kinematics or forward_kinematics) → jacobian → velocity →
// acceleration (→ inverse_dynamics); mass_matrix and gravity_term need the
// jacobian, velocity_term the velocity. A new position invalidates them all,
// a new velocity the acceleration.
enum class Stage : std::uint8_t {
  Position = 1u << 0,
  Jacobian = 1u << 1,
  Velocity = 1u << 2,
  Acceleration = 1u << 3,
  Inertia = 1u << 4,  // mass_matrix at this position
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

  // Dynamics (inverse_dynamics, mass_matrix, velocity_term, gravity_term).
  Vec3 tau = Vec3::Zero();  // total motor torque
  Vec3 tau_friction = Vec3::Zero(), tau_external = Vec3::Zero();
  // The joint-space inertia in slider coordinates, symmetric positive definite
  // [kg]: kinetic energy T = ½ ḋᵀ M_d ḋ, belt forces f = M_d d̈ + … .
  Mat3 M_d = Mat3::Zero();
  // Motor torque per slider acceleration, M = R M_d (R = diag r_i): the
  // controller's τ = M d̈ + c + G (+ friction, external). Not symmetric when
  // the pulley radii differ; motor_inertia() gives the symmetric R M_d R.
  Mat3 M = Mat3::Zero();
  Vec3 c = Vec3::Zero(), G = Vec3::Zero();  // motor torques [N·m]

  int chain = -1;  // chain at fault for the last non-Ok status, or -1

  // The Stage bits reached on the current state. Debug builds of the library
  // (NDEBUG unset) set them and abort with a message when a function's inputs
  // are missing or stale, the way Pinocchio checks a Data against its Model;
  // Release builds never touch them.
  std::uint8_t stages = 0;
};

}  // namespace lindelta
