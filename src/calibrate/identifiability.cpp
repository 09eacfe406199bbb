#include "lindelta/calibrate/identifiability.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "lindelta/calibrate/poses.hpp"
#include "lindelta/model/data.hpp"
#include "lindelta/model/kinematics.hpp"

namespace lindelta::calibrate {
namespace {

// Singular values below this (relative) are exact: the model's own structure.
constexpr double kStructural = 1e-8;
// Poses of the structural analysis: spread over the workspace, fixed.
constexpr int kStructurePoses = 120;

Eigen::VectorXd scales(int n) {
  Eigen::VectorXd s(n);
  for (int j = 0; j < n; ++j) s[j] = param_scale(j);
  return s;
}

// The order in which the QR prefers parameters as the base of a combination:
// what a person adjusts first (lengths, rail directions, slider joints), the
// encoder zeros and platform joints last.
std::vector<int> preferred_order() {
  std::vector<int> order;
  for (const int k : std::initializer_list<int>{L, SA, SB, F0, F0 + 1, F0 + 2, HOME, B, B + 1, B + 2})
    for (int i = 0; i < 3; ++i) order.push_back(kChainParams * i + k);
  return order;
}

// Gram–Schmidt in `order`: a column that adds less than `tol` of its own
// norm is dependent, written on the independent ones before it.
std::vector<Combination> combinations(const Eigen::MatrixXd& W, const std::vector<int>& order, double tol) {
  std::vector<int> kept;
  Eigen::MatrixXd Q(W.rows(), 0);
  std::vector<std::pair<int, Eigen::VectorXd>> dependent;
  for (const int j : order) {
    Eigen::VectorXd v = W.col(j);
    const double n = v.norm();
    if (!(n > 0)) continue;
    for (int pass = 0; pass < 2; ++pass) v -= Q * (Q.transpose() * v);
    if (v.norm() > tol * n) {
      kept.push_back(j);
      Q.conservativeResize(Eigen::NoChange, Q.cols() + 1);
      Q.col(Q.cols() - 1) = v / v.norm();
    } else {
      Eigen::MatrixXd WK(W.rows(), static_cast<Eigen::Index>(kept.size()));
      for (std::size_t c = 0; c < kept.size(); ++c) WK.col(static_cast<Eigen::Index>(c)) = W.col(kept[c]);
      dependent.emplace_back(j, WK.colPivHouseholderQr().solve(W.col(j)));
    }
  }
  // W θ = Σ_k W_k θ_k + Σ_j W_j θ_j = Σ_k W_k (θ_k + Σ_j β_jk θ_j).
  std::vector<Combination> out;
  for (std::size_t c = 0; c < kept.size(); ++c) {
    Combination comb;
    comb.base = kept[c];
    for (const auto& [j, beta] : dependent)
      if (std::abs(beta[static_cast<Eigen::Index>(c)]) > 1e-6) comb.dependent.emplace_back(j, beta[static_cast<Eigen::Index>(c)]);
    if (!comb.dependent.empty()) out.push_back(comb);
  }
  return out;
}

// A direction in θ by its largest parameters: "l_2 (0.71), s_2a (0.55)".
std::string describe(const Eigen::VectorXd& v) {
  std::vector<int> idx(static_cast<std::size_t>(v.size()));
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](int a, int b) { return std::abs(v[a]) > std::abs(v[b]); });
  std::string s;
  for (std::size_t k = 0; k < std::min<std::size_t>(4, idx.size()); ++k) {
    if (std::abs(v[idx[k]]) < 0.15 * std::abs(v[idx[0]])) break;
    s += fmt::format("{}{} ({:+.2f})", s.empty() ? "" : ", ", param_name(idx[k]), v[idx[k]] / v.norm());
  }
  return s;
}

}  // namespace

std::string Combination::text() const {
  std::string s = param_name(base);
  for (const auto& [j, beta] : dependent)
    s += fmt::format(" {} {}{}", beta < 0 ? "−" : "+", std::abs(std::abs(beta) - 1) < 1e-9 ? "" : fmt::format("{:.4g} ", std::abs(beta)),
                     param_name(j));
  return s;
}

Eigen::MatrixXd design_jacobian(const ErrorModel& model, const std::vector<Vec3>& P, bool with_frame) {
  const int n = with_frame ? kParams : kGeometryParams;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3 * static_cast<Eigen::Index>(P.size()), n);
  const Robot r = with_geometry(model.robot, model.nominal);
  Data data;
  Eigen::Matrix<double, 3, kGeometryParams> Jp;
  for (std::size_t k = 0; k < P.size(); ++k) {
    const auto row = static_cast<Eigen::Index>(3 * k);
    inverse_kinematics(r, data, P[k]);
    Vec3 Pk;
    if (!platform_jacobian(model, model.nominal, data.d - model.nominal.home, Pk, Jp)) continue;
    J.block<3, kGeometryParams>(row, 0) = Jp;
    if (with_frame) {
      J.block<3, 3>(row, kFrameT) = -Mat3::Identity();
      J.block<3, 3>(row, kFrameR) = skew(Pk - model.frame0.t);  // R₀ m = P − t₀
    }
  }
  return J;
}

Identifiability analyse(const ErrorModel& model, const Eigen::MatrixXd& J, bool with_frame, double tolerance) {
  Identifiability id;
  const int n = static_cast<int>(J.cols());
  id.parameters = n;
  const Eigen::VectorXd S = scales(n);

  // The structure, from poses spread over the whole workspace.
  const Eigen::MatrixXd Jr = design_jacobian(model, workspace_sample(model.robot, kStructurePoses, 7), with_frame) * S.asDiagonal();
  const Eigen::BDCSVD<Eigen::MatrixXd> rich(Jr, Eigen::ComputeThinV);
  const Eigen::VectorXd& sr = rich.singularValues();
  for (int k = 0; k < n; ++k) id.structural_rank += sr[k] > kStructural * sr[0];
  const Eigen::MatrixXd Ns = rich.matrixV().rightCols(n - id.structural_rank);
  id.combinations = combinations(Jr.leftCols(kGeometryParams), preferred_order(), 1e-6);
  if (with_frame) {
    const Eigen::BDCSVD<Eigen::MatrixXd> geo(Jr.leftCols(kGeometryParams));
    int geo_rank = 0;
    for (int k = 0; k < kGeometryParams; ++k) geo_rank += geo.singularValues()[k] > kStructural * sr[0];
    id.frame_with_robot = geo_rank == id.structural_rank;
  }

  // These poses.
  const Eigen::MatrixXd Js = J * S.asDiagonal();
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(Js, Eigen::ComputeThinV);
  const Eigen::VectorXd& sv = svd.singularValues();
  id.sigma_max = sv.size() ? sv[0] : 0;
  for (int k = 0; k < std::min<int>(n, static_cast<int>(sv.size())); ++k) id.rank += sv[k] > tolerance * id.sigma_max && id.sigma_max > 0;
  id.sigma_min = id.rank > 0 ? sv[id.rank - 1] : 0;
  id.condition = id.sigma_min > 0 ? id.sigma_max / id.sigma_min : INFINITY;
  id.sigma_min *= 1e3;  // J S is in m per mm of parameter: report mm per mm
  id.sigma_max *= 1e3;
  const Eigen::MatrixXd V = svd.matrixV();
  const Eigen::MatrixXd Na = V.rightCols(n - id.rank);
  for (int j = 0; j < n; ++j)
    if (Na.row(j).norm() < 1e-3) id.alone.push_back(j);
  // Directions the structure identifies but these poses miss.
  if (Na.cols() > 0) {
    const Eigen::MatrixXd miss = Na - Ns * (Ns.transpose() * Na);
    const Eigen::BDCSVD<Eigen::MatrixXd> m(miss, Eigen::ComputeThinU);
    for (int k = 0; k < static_cast<int>(m.singularValues().size()); ++k)
      if (m.singularValues()[k] > 0.5) id.not_excited.push_back(describe(S.asDiagonal() * m.matrixU().col(k)));
  }
  id.basis = Eigen::MatrixXd::Zero(kParams, id.rank);
  id.basis.topRows(n) = S.asDiagonal() * V.leftCols(id.rank);
  return id;
}

}  // namespace lindelta::calibrate
