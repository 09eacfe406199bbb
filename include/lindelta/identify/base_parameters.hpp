// Which parameters a stacked regressor W (rows: samples × motors, columns:
// parameters) can tell apart. Columns are first multiplied by `scale` (each
// parameter's expected magnitude), so that the singular values compare the
// torques the parameters contribute and a direction is "not excited" when its
// torque is below `tolerance` times the strongest one.
//   - rank and condition number from the SVD of the scaled W;
//   - a parameter is identifiable alone when no unexcited direction involves it;
//   - the others only in combination: a column-pivoted QR picks independent
//     parameters and writes each base parameter as θ_i + Σ β_ij θ_j over the
//     dependent ones (Gautier's numerical base parameters).
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace lindelta::identify {

struct BaseCombination {
  int base = -1;                                  // the independent parameter it is written on
  std::vector<std::pair<int, double>> dependent;  // (j, β): base value = θ_base + Σ β θ_j
};

struct BaseParameters {
  int rank = 0, n = 0;
  double condition = 0;                  // σ_max / σ_min of the scaled regressor (∞ if rank-deficient)
  Eigen::VectorXd singular_values;       // of the scaled regressor, descending
  std::vector<int> alone;                // identifiable alone
  std::vector<int> not_alone;            // involved in an unexcited direction
  std::vector<BaseCombination> combinations;  // for rank < n
};

BaseParameters base_parameters(const Eigen::MatrixXd& W, const Eigen::VectorXd& scale, double tolerance = 1e-3);

// "m_s1 + 0.81 J_m1 − 0.2 F_c1", with the given parameter names.
std::string format_combination(const BaseCombination& c, const std::vector<std::string>& names);

}  // namespace lindelta::identify
