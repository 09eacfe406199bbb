// The naive baseline: lindelta's equations (MODEL.md §2–3) written the obvious
// way with dynamic-size Eigen matrices, allocating as it goes. It exists only
// to show, in the benchmark, what fixed-size, allocation-free code buys.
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

}  // namespace lindelta::naive
