// The same linear delta robot modelled in Pinocchio as a kinematic tree plus
// loop closures: the independent oracle for lindelta's closed-form dynamics
// and the peer in the benchmark. Pinocchio stays behind this interface so
// only one translation unit pays for its headers.
//
// Tree (12 degrees of freedom): platform on prismatic X, Y, Z (mass m_p + m_load at P);
// per chain a prismatic rail joint along s_i at f0_i (slider, m_s) and a
// universal joint (revolute about t_i = s_i × n_i, then about the turned n_i)
// carrying the link rod (m_l, COM at mid-length, slender-rod inertia).
// Closures: rod tip = platform joint point P + b_i (3 per chain).
// Closed-chain inverse dynamics: RNEA(q, q̇, q̈) = S_a f + Kᵀλ, solved for the
// 3 slider forces f and the 9 closure multipliers λ, with q̇, q̈ consistent
// with K q̇ = 0 and K q̈ + K̇ q̇ = 0; then τ = r f + J_m d̈ / r.
#pragma once
#include <memory>

#include "lindelta/model/robot.hpp"

namespace lindelta::oracle {

// How the tree's joints are spelled; the same mechanism and the same q either way.
enum class Joints {
  Elementary,  // platform PX, PY, PZ; U joint RZ then RY: 12 joints
  Compact,     // platform one Translation joint; U joint one Universal joint: 7 joints
};

class PinocchioDelta {
 public:
  // Builds the tree from the robot's chains, masses, payload, gravity and drives.
  explicit PinocchioDelta(const Robot& robot, Joints joints = Joints::Elementary);
  ~PinocchioDelta();
  PinocchioDelta(const PinocchioDelta&) = delete;
  PinocchioDelta& operator=(const PinocchioDelta&) = delete;

  // Tree configuration for platform position P (slider positions from the
  // closure, upper assembly mode; U-joint angles from the link directions),
  // then forward kinematics and the closure Jacobian. False if unreachable.
  bool set_position(const Vec3& P) noexcept;

  // Motor torques with the platform velocity and acceleration independent
  // (needs set_position).
  Vec3 torque(const Vec3& xd, const Vec3& xdd) noexcept;
  // The same with the slider velocity and acceleration independent.
  Vec3 torque_joint(const Vec3& d_dot, const Vec3& d_ddot) noexcept;

  // Joint-space inertia in slider coordinates from the tree's CRBA and the
  // closure null space N (q̇ = N ḋ): M = r Nᵀ M_tree N + (J_m / r) E3.
  Mat3 mass_matrix() noexcept;

  // The per-sample job of the benchmark: the same as set_position + torque, by a
  // route exploiting the chains' independence (3×3 solves instead of 9×9 and 12×12).
  bool inverse_dynamics(const Vec3& P, const Vec3& xd, const Vec3& xdd, Vec3& tau) noexcept;

  void set_gravity(const Vec3& g) noexcept;

  // State of the last solve, for checks.
  Vec3 slider_position() const noexcept;
  Vec3 slider_velocity() const noexcept;
  Vec3 slider_acceleration() const noexcept;
  Vec3 platform_acceleration() const noexcept;
  // Max over chains of |rod tip − platform joint| from Pinocchio's own forward kinematics.
  double closure_residual() const noexcept;
  // Max |K q̇| and |K q̈ + K̇ q̇| of the last solve (should be round-off).
  double velocity_residual() const noexcept;
  double acceleration_residual() noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lindelta::oracle
