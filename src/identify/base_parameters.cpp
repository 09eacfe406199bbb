#include "lindelta/identify/base_parameters.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace lindelta::identify {

BaseParameters base_parameters(const Eigen::MatrixXd& W, const Eigen::VectorXd& scale, double tolerance) {
  BaseParameters b;
  b.n = static_cast<int>(W.cols());
  const Eigen::MatrixXd Ws = W * scale.asDiagonal();
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(Ws, Eigen::ComputeThinV);
  b.singular_values = svd.singularValues();
  const double smax = b.n > 0 ? b.singular_values[0] : 0.0;
  for (int k = 0; k < b.n; ++k)
    if (b.singular_values[k] > tolerance * smax && smax > 0) ++b.rank;
  b.condition = b.rank == b.n && b.n > 0 ? smax / b.singular_values[b.n - 1] : std::numeric_limits<double>::infinity();
  // Unexcited directions: the right singular vectors below the tolerance.
  const Eigen::MatrixXd V0 = svd.matrixV().rightCols(b.n - b.rank);
  for (int j = 0; j < b.n; ++j) (V0.row(j).norm() < 1e-3 ? b.alone : b.not_alone).push_back(j);
  if (b.rank == b.n) return b;

  // Base parameters: W_s P = Q [R11 R12]; the dependent columns are W_I β, β = R11⁻¹ R12.
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Ws);
  qr.setThreshold(tolerance);
  const int r = b.rank;
  const Eigen::MatrixXd R = qr.matrixR().topRows(b.n).template triangularView<Eigen::Upper>();
  const Eigen::MatrixXd beta =
      R.topLeftCorner(r, r).triangularView<Eigen::Upper>().solve(R.topRightCorner(r, b.n - r));
  const auto& perm = qr.colsPermutation().indices();
  for (int i = 0; i < r; ++i) {
    BaseCombination c;
    c.base = perm[i];
    for (int k = 0; k < b.n - r; ++k) {
      const int j = perm[r + k];
      // In parameter units: θ_i/s_i + β θ_j/s_j  →  θ_i + β (s_i/s_j) θ_j.
      const double coef = beta(i, k) * scale[c.base] / scale[j];
      if (std::abs(beta(i, k)) > 1e-6) c.dependent.emplace_back(j, coef);
    }
    if (!c.dependent.empty()) b.combinations.push_back(c);
  }
  return b;
}

std::string format_combination(const BaseCombination& c, const std::vector<std::string>& names) {
  std::string s = names[static_cast<std::size_t>(c.base)];
  for (const auto& [j, coef] : c.dependent)
    s += fmt::format(" {} {:.4g} {}", coef < 0 ? "−" : "+", std::abs(coef), names[static_cast<std::size_t>(j)]);
  return s;
}

}  // namespace lindelta::identify
