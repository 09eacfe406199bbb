// The naive baseline: the paper's form of the dynamics (link Jacobians J_vi,
// J_ωi, the rod inertia tensor, ω̇ and ω × Iω; docs/model.md §5) written the
// obvious way with dynamic-size Eigen matrices, allocating as it goes. An
// independent route to lindelta's torques and inertia for the tests, and in
// the benchmark what fixed-size code with the reduced equations buys.
#pragma once
#include <Eigen/Core>

#include "lindelta/model/robot.hpp"

namespace lindelta::naive {

struct NaiveRobot {
  Eigen::MatrixXd f0, s, b;  // 3×3, column i = chain i
  Eigen::VectorXd l, m_s, m_l, r, J_m;
  double m_platform = 0;  // m_p + m_load
  Eigen::VectorXd g;
};

NaiveRobot to_naive(const Robot& robot);

// Motor torques for platform position, velocity, acceleration (no friction,
// no external force). Returns an empty vector if the pose is unreachable.
Eigen::VectorXd inverse_dynamics(const NaiveRobot& robot, const Eigen::VectorXd& P,
                                 const Eigen::VectorXd& xd, const Eigen::VectorXd& xdd);

// The paper's joint-space inertia, motor torque per slider acceleration:
// M = R (J⁻ᵀ Λ J⁻¹ + diag m_s) + diag(J_m / r), with the platform-space
// Λ = (m_p + m_load) E3 + Σ [m_l J_viᵀ J_vi + J_ωiᵀ I_i J_ωi]. Empty if unreachable.
Eigen::MatrixXd mass_matrix(const NaiveRobot& robot, const Eigen::VectorXd& P);

}  // namespace lindelta::naive
