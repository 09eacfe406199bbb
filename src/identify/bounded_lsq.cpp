#include "lindelta/identify/bounded_lsq.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace lindelta::identify {
namespace {

// Unconstrained least squares on the columns in `passive` (others zero).
Eigen::VectorXd solve_on(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const std::vector<bool>& passive) {
  const Eigen::Index n = A.cols();
  std::vector<Eigen::Index> cols;
  for (Eigen::Index j = 0; j < n; ++j)
    if (passive[static_cast<std::size_t>(j)]) cols.push_back(j);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
  if (cols.empty()) return z;
  Eigen::MatrixXd Ap(A.rows(), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t k = 0; k < cols.size(); ++k) Ap.col(static_cast<Eigen::Index>(k)) = A.col(cols[k]);
  const Eigen::VectorXd zp = Ap.colPivHouseholderQr().solve(b);
  for (std::size_t k = 0; k < cols.size(); ++k) z[cols[k]] = zp[static_cast<Eigen::Index>(k)];
  return z;
}

}  // namespace

BoundedLsq nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, int max_iterations) {
  const Eigen::Index n = A.cols();
  if (max_iterations < 0) max_iterations = static_cast<int>(3 * n);
  BoundedLsq r;
  r.x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(static_cast<std::size_t>(n), false);
  const double tol = 10.0 * std::numeric_limits<double>::epsilon() * A.cwiseAbs().colwise().sum().maxCoeff() *
                     static_cast<double>(std::max(A.rows(), n));
  Eigen::VectorXd w = A.transpose() * (b - A * r.x);
  for (;;) {
    // The most promising bound to release (largest gradient among the active set).
    Eigen::Index best = -1;
    double wmax = tol;
    for (Eigen::Index j = 0; j < n; ++j)
      if (!passive[static_cast<std::size_t>(j)] && w[j] > wmax) {
        wmax = w[j];
        best = j;
      }
    if (best < 0) break;
    if (r.iterations >= max_iterations) {
      r.converged = false;
      break;
    }
    passive[static_cast<std::size_t>(best)] = true;
    // Inner loop: step toward the passive-set solution, dropping variables that hit 0.
    for (;;) {
      ++r.iterations;
      const Eigen::VectorXd z = solve_on(A, b, passive);
      bool feasible = true;
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[static_cast<std::size_t>(j)] && z[j] <= 0) feasible = false;
      if (feasible) {
        r.x = z;
        break;
      }
      double alpha = 1.0;
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[static_cast<std::size_t>(j)] && z[j] <= 0) alpha = std::min(alpha, r.x[j] / (r.x[j] - z[j]));
      r.x += alpha * (z - r.x);
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[static_cast<std::size_t>(j)] && r.x[j] <= tol) {
          passive[static_cast<std::size_t>(j)] = false;
          r.x[j] = 0.0;
        }
      if (r.iterations >= max_iterations) {
        r.converged = false;
        break;
      }
    }
    if (!r.converged) break;
    w = A.transpose() * (b - A * r.x);
  }
  r.at_bound.resize(static_cast<std::size_t>(n));
  for (Eigen::Index j = 0; j < n; ++j) r.at_bound[static_cast<std::size_t>(j)] = !passive[static_cast<std::size_t>(j)];
  return r;
}

BoundedLsq lower_bounded_lsq(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& lower) {
  // Free unknowns (lower = −∞) are split as x = x⁺ − x⁻, both ≥ 0; bounded ones shift to x − lower ≥ 0.
  const Eigen::Index n = A.cols();
  std::vector<Eigen::Index> free_cols;
  Eigen::VectorXd shift = Eigen::VectorXd::Zero(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    if (std::isfinite(lower[j]))
      shift[j] = lower[j];
    else
      free_cols.push_back(j);
  }
  Eigen::MatrixXd Ae(A.rows(), n + static_cast<Eigen::Index>(free_cols.size()));
  Ae.leftCols(n) = A;
  for (std::size_t k = 0; k < free_cols.size(); ++k) Ae.col(n + static_cast<Eigen::Index>(k)) = -A.col(free_cols[k]);
  BoundedLsq r = nnls(Ae, b - A * shift);
  Eigen::VectorXd x = r.x.head(n) + shift;
  std::vector<bool> at(static_cast<std::size_t>(n));
  for (Eigen::Index j = 0; j < n; ++j) at[static_cast<std::size_t>(j)] = std::isfinite(lower[j]) && r.at_bound[static_cast<std::size_t>(j)];
  for (std::size_t k = 0; k < free_cols.size(); ++k) {
    x[free_cols[k]] -= r.x[n + static_cast<Eigen::Index>(k)];
  }
  r.x = x;
  r.at_bound = at;
  return r;
}

}  // namespace lindelta::identify
