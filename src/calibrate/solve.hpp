// The least-squares solver of calibrate(): Levenberg–Marquardt from Eigen
// (unsupported/Eigen/LevenbergMarquardt, a port of MINPACK's lmder) over
// θ = B z, with the analytic Jacobian of error_model.hpp.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "lindelta/calibrate/error_model.hpp"

namespace lindelta::calibrate::detail {

struct Solution {
  Eigen::VectorXd theta;  // B z at the minimum
  Eigen::VectorXd z;
  int iterations = 0, evaluations = 0;
  std::string status;     // how it ended, in words
  bool converged = false;
};

// B: n × r (n = 30 without the device frame, 36 with it).
Solution least_squares(const ErrorModel& model, const std::vector<Measurement>& rows, const Eigen::MatrixXd& B);

// J_z = J_θ B at z (the fit's own Jacobian), for the covariance.
Eigen::MatrixXd fit_jacobian(const ErrorModel& model, const std::vector<Measurement>& rows, const Eigen::MatrixXd& B,
                             const Eigen::VectorXd& z);

}  // namespace lindelta::calibrate::detail
