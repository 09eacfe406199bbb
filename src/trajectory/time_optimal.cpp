#include "lindelta/trajectory/time_optimal.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"

namespace lindelta {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// a u + b x ≤ c.
struct HalfPlane {
  double a, b, c;
};

// The half-planes on (u_k, x_k) of interval k: the rows of point k, 0 ≤ x ≤
// x_max, and (interpolation) the rows of point k + 1 at its x = x + 2Δu, so
// that a constant u_k keeps every limit at both ends of its interval, not
// only where it starts.
void interval_half_planes(const ScalingProblem& pb, std::size_t k, std::vector<HalfPlane>& out) {
  out.clear();
  const std::size_t m = static_cast<std::size_t>(pb.rows_per_point);
  const auto add = [&](std::size_t p, double D2) {
    const ScalingRow* r = &pb.rows[p * m];
    for (std::size_t i = 0; i < m; ++i) {
      const double a = r[i].alpha + D2 * r[i].beta;  // α u + β (x + 2Δu)
      if (std::isfinite(r[i].hi)) out.push_back({a, r[i].beta, r[i].hi - r[i].gamma});
      if (std::isfinite(r[i].lo)) out.push_back({-a, -r[i].beta, r[i].gamma - r[i].lo});
    }
    if (std::isfinite(pb.x_max[p])) out.push_back({D2, 1, pb.x_max[p]});
  };
  add(k, 0.0);
  if (k + 1 < pb.s.size()) add(k + 1, 2 * (pb.s[k + 1] - pb.s[k]));
  out.push_back({0, -1, 0});
}

// The x for which some u satisfies every half-plane: eliminate u pairwise
// (each lower bound on u against each upper bound), an interval [lo, hi].
// Returns false if it is empty.
bool project(const std::vector<HalfPlane>& hp, double& lo, double& hi) {
  lo = 0;
  hi = kInf;
  const auto bound = [&](double B, double C, double sB, double sC) {
    if (std::abs(B) <= 1e-12 * sB) return C >= -1e-12 * sC;  // 0·x ≤ C
    if (B > 0) hi = std::min(hi, C / B); else lo = std::max(lo, C / B);
    return true;
  };
  for (const HalfPlane& h : hp) {
    if (h.a != 0) continue;
    if (!bound(h.b, h.c, std::abs(h.b), std::abs(h.c) + 1e-300)) return false;
  }
  for (const HalfPlane& l : hp) {
    if (!(l.a < 0)) continue;
    for (const HalfPlane& u : hp) {
      if (!(u.a > 0)) continue;
      // u.a · l + (−l.a) · u: (u.a l.b − l.a u.b) x ≤ u.a l.c − l.a u.c
      const double B = u.a * l.b - l.a * u.b, C = u.a * l.c - l.a * u.c;
      if (!bound(B, C, std::abs(u.a * l.b) + std::abs(l.a * u.b), std::abs(u.a * l.c) + std::abs(l.a * u.c) + 1e-300))
        return false;
    }
  }
  return lo <= hi * (1 + 1e-12) + 1e-15;
}

// The largest u at x that every half-plane allows.
double max_u(const std::vector<HalfPlane>& hp, double x) {
  double u = kInf;
  for (const HalfPlane& h : hp)
    if (h.a > 0) u = std::min(u, (h.c - h.b * x) / h.a);
  return u;
}

}  // namespace

std::vector<double> uniform_grid(double length, int n) {
  if (n < 1) throw std::invalid_argument("uniform_grid: at least one interval");
  std::vector<double> g(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) g[static_cast<std::size_t>(k)] = length * k / n;
  return g;
}

std::vector<double> default_grid(const BlendedPath& path) {
  const std::vector<double> b = path.breaks();
  const std::vector<bool> blend = path.blends();
  std::vector<double> g;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double s0 = b[i], s1 = i + 1 < b.size() ? b[i + 1] : path.length();
    const int n = std::max(8, static_cast<int>(std::ceil((s1 - s0) / (blend[i] ? 0.25e-3 : 2e-3))));
    for (int k = 0; k < n; ++k) g.push_back(s0 + (s1 - s0) * k / n);
  }
  g.push_back(path.length());
  return g;
}

namespace {
void check_grid(const std::vector<double>& grid, const BlendedPath& path) {
  if (grid.size() < 2 || grid.front() != 0 || std::abs(grid.back() - path.length()) > 1e-12)
    throw std::invalid_argument("a scaling grid runs from 0 to the path's length");
  for (std::size_t k = 1; k < grid.size(); ++k)
    if (!(grid[k] > grid[k - 1])) throw std::invalid_argument("a scaling grid must increase");
}
}  // namespace

ScalingProblem torque_problem(const Robot& robot, const BlendedPath& path, const MotionLimits& lim,
                              const std::vector<double>& grid) {
  check_grid(grid, path);
  ScalingProblem pb;
  const std::size_t n = grid.size();
  pb.rows_per_point = 6;
  pb.s.resize(n);
  pb.rows.resize(n * 6);
  pb.x_max.resize(n);
  Vec3 tau_lim;
  for (int i = 0; i < 3; ++i) {
    const Drive& dr = robot.drive[i];
    tau_lim[i] = lim.max_torque[i] - std::abs(dr.F_c) - std::abs(dr.F_v) * lim.max_velocity / dr.r;
  }
  Data data;
  for (std::size_t k = 0; k < n; ++k) {
    const double s = grid[k];
    pb.s[k] = s;
    const PathPoint pp = path.eval(s);
    // With Ṗ = P', P̈ = P'': ḋ = d', d̈ = d'' (= J P'' + u(P')), c = c(d, d').
    const Status st = kinematics(robot, data, pp.p, pp.dp, pp.ddp);
    if (st != Status::Ok)
      throw PathError(s, pp.p, st, data.chain,
                      fmt::format("at ({:.4f}, {:.4f}, {:.4f}) m: {}{}", pp.p.x(), pp.p.y(), pp.p.z(), to_string(st),
                                  data.chain >= 0 ? fmt::format(" (chain {})", data.chain + 1) : ""));
    joint_terms(robot, data);
    const Vec3 a = data.M * data.d_dot, b = data.M * data.d_ddot + data.c;
    ScalingRow* r = &pb.rows[k * 6];
    double x_max = kInf;
    for (int i = 0; i < 3; ++i) {
      r[i] = {a[i], b[i], data.G[i], -tau_lim[i], tau_lim[i]};
      r[3 + i] = {data.d_dot[i], data.d_ddot[i], 0, -lim.max_acceleration, lim.max_acceleration};
      const double dd = std::abs(data.d_dot[i]);
      if (dd > 0) x_max = std::min(x_max, (lim.max_velocity / dd) * (lim.max_velocity / dd));
    }
    pb.x_max[k] = x_max;
  }
  return pb;
}

ScalingProblem cartesian_problem(const BlendedPath& path, double v_max, double a_max, const std::vector<double>& grid) {
  check_grid(grid, path);
  constexpr int sides = 16;  // 8 rows, each bounding both ways
  ScalingProblem pb;
  const std::size_t n = grid.size();
  pb.rows_per_point = sides / 2;
  pb.s.resize(n);
  pb.rows.resize(n * (sides / 2));
  pb.x_max.resize(n);
  const double reach = a_max * std::cos(M_PI / sides);  // inscribed polygon
  for (std::size_t k = 0; k < n; ++k) {
    const double s = grid[k];
    pb.s[k] = s;
    const PathPoint pp = path.eval(s);
    // P̈ = P' u + P'' x in the orthonormal frame (e1 along P', e2 ⊥ in the plane of P''):
    // p = |P'| u + (P''·e1) x, q = |P''⊥| x; the disc p² + q² ≤ a².
    const double np = pp.dp.norm();
    const Vec3 e1 = pp.dp / np;
    const double along = pp.ddp.dot(e1), across = (pp.ddp - along * e1).norm();
    for (int m = 0; m < sides / 2; ++m) {
      const double th = 2 * M_PI * m / sides, c = std::cos(th), sn = std::sin(th);
      pb.rows[k * (sides / 2) + m] = {c * np, c * along + sn * across, 0, -reach, reach};
    }
    pb.x_max[k] = (v_max / np) * (v_max / np);
  }
  return pb;
}

std::vector<double> max_speed_curve(const ScalingProblem& pb) {
  std::vector<double> out(pb.s.size(), 0.0);
  std::vector<HalfPlane> hp;
  for (std::size_t k = 0; k < pb.s.size(); ++k) {
    hp.clear();
    const std::size_t m = static_cast<std::size_t>(pb.rows_per_point);
    for (std::size_t i = 0; i < m; ++i) {
      const ScalingRow& r = pb.rows[k * m + i];
      if (std::isfinite(r.hi)) hp.push_back({r.alpha, r.beta, r.hi - r.gamma});
      if (std::isfinite(r.lo)) hp.push_back({-r.alpha, -r.beta, r.gamma - r.lo});
    }
    hp.push_back({0, -1, 0});
    if (std::isfinite(pb.x_max[k])) hp.push_back({0, 1, pb.x_max[k]});
    double lo, hi;
    out[k] = project(hp, lo, hi) && std::isfinite(hi) ? std::sqrt(hi) : 0.0;
  }
  return out;
}

SpeedProfile solve_time_optimal(const ScalingProblem& pb) {
  const std::size_t n = pb.s.size();
  if (n < 2) throw std::invalid_argument("solve_time_optimal: at least two grid points");
  std::vector<double> klo(n), khi(n);
  std::vector<HalfPlane> hp;
  hp.reserve(static_cast<std::size_t>(4 * pb.rows_per_point + 6));
  const auto fail = [&](std::size_t k) {
    return InfeasibleError(pb.s[k], -1,
                           fmt::format("no admissible speed at s = {:.4f} m of {:.4f} m: a limit is exceeded even at rest",
                                       pb.s[k], pb.s.back()));
  };
  // Backward: K_N = {0}; K_k = {x : some admissible u at (k, x) reaches K_{k+1}}.
  interval_half_planes(pb, n - 1, hp);
  double lo, hi;
  if (!project(hp, lo, hi) || lo > 1e-12) throw fail(n - 1);
  klo[n - 1] = khi[n - 1] = 0;
  for (std::size_t k = n - 1; k-- > 0;) {
    const double D2 = 2 * (pb.s[k + 1] - pb.s[k]);
    interval_half_planes(pb, k, hp);
    hp.push_back({D2, 1, khi[k + 1]});    // x + 2Δu ≤ max K_{k+1}
    hp.push_back({-D2, -1, -klo[k + 1]}); // x + 2Δu ≥ min K_{k+1}
    if (!project(hp, lo, hi)) throw fail(k);
    klo[k] = lo;
    khi[k] = hi;
  }
  if (klo[0] > 1e-12) throw fail(0);
  // Forward: from rest, the largest u that stays controllable.
  SpeedProfile prof;
  const std::size_t reserve = n;
  prof.t.reserve(reserve);
  prof.s.reserve(reserve);
  prof.v.reserve(reserve);
  prof.a.reserve(reserve);
  prof.j.reserve(reserve);
  double x = 0, t = 0;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double D = pb.s[k + 1] - pb.s[k];
    interval_half_planes(pb, k, hp);
    hp.push_back({2 * D, 1, khi[k + 1]});
    double u = max_u(hp, x);
    double x1 = std::clamp(x + 2 * D * u, klo[k + 1], khi[k + 1]);
    if (k + 2 == n) x1 = 0;
    x1 = std::max(x1, 0.0);
    u = (x1 - x) / (2 * D);
    prof.push(t, pb.s[k], std::sqrt(x), u, 0.0);
    const double den = std::sqrt(x) + std::sqrt(x1);
    if (!(den > 0)) throw fail(k);
    t += 2 * D / den;
    x = x1;
  }
  prof.push(t, pb.s[n - 1], 0.0, 0.0, 0.0);
  return prof;
}

}  // namespace lindelta
