// Least squares with lower bounds, for physically consistent parameters
// (masses and inertias positive, friction non-negative): Lawson and Hanson's
// active-set NNLS (the algorithm of scipy.optimize.nnls) on x − lower.
// Meant for tens of unknowns and thousands of rows. Allocates.
#pragma once
#include <Eigen/Core>
#include <vector>

namespace lindelta::identify {

struct BoundedLsq {
  Eigen::VectorXd x;
  std::vector<bool> at_bound;  // x_j = lower_j (the bound is active)
  int iterations = 0;
  bool converged = true;
};

// min ‖A x − b‖ subject to x ≥ 0.
BoundedLsq nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, int max_iterations = -1);

// min ‖A x − b‖ subject to x ≥ lower (−∞ allowed: that unknown is free).
BoundedLsq lower_bounded_lsq(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& lower);

}  // namespace lindelta::identify
