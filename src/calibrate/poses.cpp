#include "lindelta/calibrate/poses.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <functional>
#include <random>

#include "csv.hpp"
#include "lindelta/calibrate/error.hpp"
#include "lindelta/calibrate/identifiability.hpp"
#include "lindelta/model/data.hpp"
#include "lindelta/model/kinematics.hpp"

namespace lindelta::calibrate {
namespace {

struct Box {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
};

// The platform positions of sliders spread over their travel bound the workspace.
Box bounding_box(const Robot& robot) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  Data data;
  Box b;
  for (int k = 0; k < 4000; ++k) {
    Vec3 d;
    for (int i = 0; i < 3; ++i) {
      const Chain& ch = robot.chain[static_cast<std::size_t>(i)];
      d[i] = ch.d_min + (ch.d_max - ch.d_min) * u(rng);
    }
    const Status st = forward_kinematics(robot, data, d);
    if (st != Status::Ok && st != Status::OutOfTravel) continue;
    b.lo = b.lo.cwiseMin(data.P);
    b.hi = b.hi.cwiseMax(data.P);
  }
  if (!(b.lo.x() < b.hi.x())) throw CalibrateError(fmt::format("robot '{}': no platform position in the rails' travel", robot.name));
  const Vec3 pad = 0.02 * (b.hi - b.lo);
  b.lo -= pad;
  b.hi += pad;
  return b;
}

double volume_fraction(const Robot& robot, const Box& b, const WorkspaceMargins& m) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  int in = 0;
  constexpr int kTries = 4000;
  for (int k = 0; k < kTries; ++k) {
    const Vec3 P = b.lo + (b.hi - b.lo).cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
    in += in_workspace(robot, P, m);
  }
  return static_cast<double>(in) / kTries;
}

Eigen::MatrixXd structural_basis(const Eigen::MatrixXd& Js) {
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(Js, Eigen::ComputeThinV);
  int r = 0;
  for (int k = 0; k < static_cast<int>(svd.singularValues().size()); ++k)
    r += svd.singularValues()[k] > 1e-8 * svd.singularValues()[0];
  return svd.matrixV().leftCols(r);
}

double lambda_min(const Eigen::MatrixXd& A) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly).eigenvalues()[0];
}

// σ_min and condition number of the information matrix A = Σ GᵀG.
std::pair<double, double> spectrum(const Eigen::MatrixXd& A) {
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly).eigenvalues();
  const double lo = std::max(ev[0], 0.0), hi = ev[ev.size() - 1];
  return {1e3 * std::sqrt(lo), lo > 0 ? std::sqrt(hi / lo) : INFINITY};  // mm per mm (J S is in m per mm)
}

// Candidates, each pose's block of the scaled Jacobian in the identifiable directions.
struct Candidates {
  std::vector<Vec3> P;
  std::vector<Eigen::MatrixXd> G;  // 3 × r
  Eigen::MatrixXd info(const std::vector<int>& chosen) const {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(G[0].cols(), G[0].cols());
    for (const int k : chosen) A += G[static_cast<std::size_t>(k)].transpose() * G[static_cast<std::size_t>(k)];
    return A;
  }
};

Candidates candidates(const Setup& setup, const std::vector<Vec3>& P, bool with_frame) {
  const ErrorModel model(setup.robot, geometry_of(setup));
  const int n = with_frame ? kParams : kGeometryParams;
  Eigen::VectorXd S(n);
  for (int j = 0; j < n; ++j) S[j] = param_scale(j);
  const Eigen::MatrixXd Js = design_jacobian(model, P, with_frame) * S.asDiagonal();
  const Eigen::MatrixXd Bs = structural_basis(Js);
  Candidates c;
  c.P = P;
  for (std::size_t k = 0; k < P.size(); ++k) c.G.push_back(Js.middleRows(static_cast<Eigen::Index>(3 * k), 3) * Bs);
  return c;
}

// D-optimal greedy: each pose adds the most to log det A, none within `spacing` of another.
std::vector<int> greedy(const Candidates& c, int n, double spacing) {
  const auto r = c.G[0].cols();
  double mean_trace = 0;
  for (const auto& G : c.G) mean_trace += (G.transpose() * G).trace() / static_cast<double>(c.G.size());
  Eigen::MatrixXd A = 1e-9 * mean_trace * Eigen::MatrixXd::Identity(r, r);
  std::vector<int> chosen;
  std::vector<char> allowed(c.P.size(), 1);
  for (int step = 0; step < n; ++step) {
    const Eigen::MatrixXd Ainv = A.ldlt().solve(Eigen::MatrixXd::Identity(r, r));
    int best = -1;
    double best_score = -1;
    for (std::size_t k = 0; k < c.P.size(); ++k) {
      if (!allowed[k]) continue;
      const Mat3 M = Mat3::Identity() + c.G[k] * Ainv * c.G[k].transpose();
      const double score = M.determinant();
      if (score > best_score) best_score = score, best = static_cast<int>(k);
    }
    if (best < 0) break;  // the spacing leaves no room: fewer poses fit
    chosen.push_back(best);
    A += c.G[static_cast<std::size_t>(best)].transpose() * c.G[static_cast<std::size_t>(best)];
    for (std::size_t k = 0; k < c.P.size(); ++k)
      if ((c.P[k] - c.P[static_cast<std::size_t>(best)]).norm() < spacing) allowed[k] = 0;
  }
  return chosen;
}

// Exchanges: replace a pose by the candidate that raises λ_min(A) most, among
// those the first-order score ranks highest along A's weakest direction.
void exchange(const Candidates& c, std::vector<int>& chosen, double spacing, int passes) {
  constexpr int kTry = 16;
  for (int pass = 0; pass < passes; ++pass) {
    bool improved = false;
    for (std::size_t i = 0; i < chosen.size(); ++i) {
      const Eigen::MatrixXd& Gi = c.G[static_cast<std::size_t>(chosen[i])];
      const Eigen::MatrixXd A = c.info(chosen);
      const double now = lambda_min(A);
      const Eigen::MatrixXd Am = A - Gi.transpose() * Gi;
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Am);
      const Eigen::VectorXd v = es.eigenvectors().col(0);
      std::vector<std::pair<double, int>> ranked;
      for (std::size_t k = 0; k < c.P.size(); ++k) {
        bool ok = true;
        for (std::size_t j = 0; j < chosen.size() && ok; ++j)
          ok = j == i || (c.P[k] - c.P[static_cast<std::size_t>(chosen[j])]).norm() >= spacing;
        if (ok) ranked.emplace_back((c.G[k] * v).squaredNorm(), static_cast<int>(k));
      }
      const std::size_t m = std::min<std::size_t>(kTry, ranked.size());
      std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(m), ranked.end(), std::greater<>());
      int best = chosen[i];
      double best_l = now;
      for (std::size_t q = 0; q < m; ++q) {
        const Eigen::MatrixXd& G = c.G[static_cast<std::size_t>(ranked[q].second)];
        const double l = lambda_min(Am + G.transpose() * G);
        if (l > best_l * (1 + 1e-9)) best_l = l, best = ranked[q].second;
      }
      if (best != chosen[i]) chosen[i] = best, improved = true;
    }
    if (!improved) break;
  }
}

PoseDesign finish(const Candidates& c, const std::vector<int>& chosen, const Candidates& random, double spacing) {
  PoseDesign d;
  std::vector<Vec3> P;
  for (const int k : chosen) P.push_back(c.P[static_cast<std::size_t>(k)]);
  d.poses = tour(P);
  std::tie(d.sigma_min, d.condition) = spectrum(c.info(chosen));
  std::vector<int> all(random.P.size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = static_cast<int>(k);
  std::tie(d.sigma_min_random, d.condition_random) = spectrum(random.info(all));
  d.spacing = spacing;
  return d;
}

void check_count(int n) {
  if (n < 7 || n > 1000) throw CalibrateError(fmt::format("{} poses: a calibration needs 7 to 1000", n));
}

}  // namespace

bool in_workspace(const Robot& robot, const Vec3& P, const WorkspaceMargins& m) {
  Data data;
  if (inverse_kinematics(robot, data, P) != Status::Ok) return false;
  for (std::size_t i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    if (data.d[static_cast<int>(i)] < ch.d_min + m.travel || data.d[static_cast<int>(i)] > ch.d_max - m.travel) return false;
  }
  jacobian(robot, data);
  return data.margins.min_transmission > robot.singular.min_transmission + m.singular &&
         data.margins.det_Jx > robot.singular.min_det_Jx + m.singular;
}

std::vector<Vec3> workspace_sample(const Robot& robot, int n, unsigned seed, const WorkspaceMargins& margins) {
  const Box b = bounding_box(robot);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> out;
  for (long tries = 0; static_cast<int>(out.size()) < n; ++tries) {
    if (tries > 2000L * n + 100000)
      throw CalibrateError(fmt::format("robot '{}': its workspace (sliders {} m inside the travel, margins {} above the "
                                       "singularity limits) is too small to place {} poses", robot.name, margins.travel,
                                       margins.singular, n));
    const Vec3 P = b.lo + (b.hi - b.lo).cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
    if (in_workspace(robot, P, margins)) out.push_back(P);
  }
  return out;
}

PoseDesign design_poses(const Setup& setup, int n, bool with_frame, unsigned seed) {
  check_count(n);
  const Robot& robot = setup.robot;
  const Box b = bounding_box(robot);
  const double volume = (b.hi - b.lo).prod() * volume_fraction(robot, b, {});
  const double spacing = 0.5 * std::cbrt(volume / n);
  const Candidates c = candidates(setup, workspace_sample(robot, std::max(1500, std::min(8 * n, 3000)), seed), with_frame);
  const Candidates random = candidates(setup, workspace_sample(robot, n, seed + 1000), with_frame);
  std::vector<int> chosen = greedy(c, n, spacing);
  if (static_cast<int>(chosen.size()) < n)
    throw CalibrateError(fmt::format("robot '{}': only {} poses {:.0f} mm apart fit its workspace, not {}", robot.name,
                                     chosen.size(), spacing * 1e3, n));
  exchange(c, chosen, spacing, n > 300 ? 1 : 3);
  return finish(c, chosen, random, spacing);
}

PoseDesign uniform_poses(const Setup& setup, int n, unsigned seed, bool with_frame) {
  check_count(n);
  const Candidates c = candidates(setup, workspace_sample(setup.robot, n, seed + 2000), with_frame);
  std::vector<int> all(c.P.size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = static_cast<int>(k);
  return finish(c, all, c, 0);
}

std::vector<Vec3> tour(std::vector<Vec3> p) {
  if (p.size() < 3) return p;
  // Start nearest the centroid (where a run usually stands), then nearest neighbour.
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& q : p) centroid += q / static_cast<double>(p.size());
  std::size_t first = 0;
  for (std::size_t k = 1; k < p.size(); ++k)
    if ((p[k] - centroid).norm() < (p[first] - centroid).norm()) first = k;
  std::swap(p[0], p[first]);
  for (std::size_t k = 1; k < p.size(); ++k) {
    std::size_t best = k;
    for (std::size_t j = k + 1; j < p.size(); ++j)
      if ((p[j] - p[k - 1]).norm() < (p[best] - p[k - 1]).norm()) best = j;
    std::swap(p[k], p[best]);
  }
  // 2-opt on the open path: reverse p[i..j] while that shortens it.
  for (bool better = true; better;) {
    better = false;
    for (std::size_t i = 1; i + 1 < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        const double before = (p[i] - p[i - 1]).norm() + (j + 1 < p.size() ? (p[j + 1] - p[j]).norm() : 0.0);
        const double after = (p[j] - p[i - 1]).norm() + (j + 1 < p.size() ? (p[j + 1] - p[i]).norm() : 0.0);
        if (after < before - 1e-12) {
          std::reverse(p.begin() + static_cast<std::ptrdiff_t>(i), p.begin() + static_cast<std::ptrdiff_t>(j + 1));
          better = true;
        }
      }
  }
  return p;
}

std::string poses_csv(const std::vector<Vec3>& poses) {
  std::string out = "x,y,z\n";
  for (const Vec3& p : poses) out += fmt::format("{:.17g},{:.17g},{:.17g}\n", p.x(), p.y(), p.z());
  return out;
}

std::vector<Vec3> read_poses(const std::string& path) {
  const std::string text = csv::read(path);
  const csv::Table t = csv::parse(text, path, "a poses file starts with the header x,y,z");
  const int cx = t.column("x"), cy = t.column("y"), cz = t.column("z");
  if (cx < 0 || cy < 0 || cz < 0) throw CalibrateError(fmt::format("{}:1: the header must name x,y,z", path));
  std::vector<Vec3> out;
  for (const csv::Table::Row& r : t.rows) out.emplace_back(t.number(r, cx, "x"), t.number(r, cy, "y"), t.number(r, cz, "z"));
  if (out.empty()) throw CalibrateError(fmt::format("{}: a header but no pose", path));
  return out;
}

}  // namespace lindelta::calibrate
