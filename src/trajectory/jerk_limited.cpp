#include "lindelta/trajectory/jerk_limited.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <ruckig/ruckig.hpp>
#include <stdexcept>

namespace lindelta {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

SpeedProfile jerk_limited_profile(double length, const PathLimits& lim, double v0, double v1) {
  if (!(length > 0) || !(lim.velocity > 0) || !(lim.acceleration > 0) || !(lim.jerk > 0))
    throw std::invalid_argument(fmt::format("jerk-limited profile: length {} m, limits v {} a {} j {} must be > 0",
                                            length, lim.velocity, lim.acceleration, lim.jerk));
  ruckig::Ruckig<1> otg;
  ruckig::InputParameter<1> in;
  in.current_position = {0.0};
  in.current_velocity = {v0};
  in.current_acceleration = {0.0};
  in.target_position = {length};
  in.target_velocity = {v1};
  in.target_acceleration = {0.0};
  in.max_velocity = {lim.velocity};
  in.max_acceleration = {lim.acceleration};
  in.max_jerk = {lim.jerk};
  ruckig::Trajectory<1> traj;
  const ruckig::Result r = otg.calculate(in, traj);
  if (r != ruckig::Result::Working) throw std::runtime_error(fmt::format("Ruckig found no profile (result {})", static_cast<int>(r)));
  // Ruckig's profile: seven phases of constant jerk j[i] lasting t[i], with
  // the state (p, v, a) at each phase start; within its limits there is no
  // brake phase before them.
  const auto profiles = traj.get_profiles();
  const ruckig::Profile& p = profiles[0][0];
  if (p.brake.duration > 0) throw std::runtime_error("Ruckig profile starts with a brake phase");
  SpeedProfile prof;
  double t = 0;
  for (int i = 0; i < 7; ++i) {
    if (!(p.t[i] > 0)) continue;
    prof.push(t, p.p[i], p.v[i], p.a[i], p.j[i]);
    t += p.t[i];
  }
  prof.push(t, length, v1, 0.0, 0.0);
  return prof;
}

namespace {

// worst_ratio of a profile of one piece that starts at s0 on the path
// (infinite if it ever moves backwards); stops early once above `stop`.
double ratio_over(const ScalingProblem& pb, const SpeedProfile& prof, double s0, double dt, double stop = kInf) {
  const std::size_t m = static_cast<std::size_t>(pb.rows_per_point), n = pb.s.size();
  std::size_t k = static_cast<std::size_t>(std::upper_bound(pb.s.begin(), pb.s.end(), s0) - pb.s.begin());
  k = std::min(k > 0 ? k - 1 : 0, n - 2);
  double worst = 0;
  const double T = prof.duration();
  const long steps = std::max(1L, static_cast<long>(std::ceil(T / dt)));
  for (long q = 0; q <= steps; ++q) {
    // Sample inside (0, T): at() gives rest at the ends themselves.
    const double t = std::clamp(T * q / steps, 1e-12 * T, T * (1 - 1e-12));
    const PathState st = prof.at(t);
    if (st.v < -1e-9) return kInf;
    const double s = s0 + st.s;
    while (k + 2 < n && pb.s[k + 1] <= s) ++k;
    const double w = std::clamp((s - pb.s[k]) / (pb.s[k + 1] - pb.s[k]), 0.0, 1.0);
    const double x = st.v * st.v;
    const double xm = (1 - w) * pb.x_max[k] + w * pb.x_max[k + 1];
    if (std::isfinite(xm)) worst = std::max(worst, std::sqrt(x / xm));
    for (std::size_t i = 0; i < m; ++i) {
      const ScalingRow& r0 = pb.rows[k * m + i];
      const ScalingRow& r1 = pb.rows[(k + 1) * m + i];
      const double val =
          (1 - w) * (r0.alpha * st.a + r0.beta * x + r0.gamma) + w * (r1.alpha * st.a + r1.beta * x + r1.gamma);
      worst = std::max(worst, val >= 0 ? val / r0.hi : val / r0.lo);
    }
    if (worst > stop) return worst;
  }
  return worst;
}

// The largest constant speed (s̈ = 0) at grid point k: ṡ² ≤ x_max and every
// row's β x + γ within its bounds (times `ceiling`).
double constant_speed_at(const ScalingProblem& pb, std::size_t k, double ceiling) {
  const std::size_t m = static_cast<std::size_t>(pb.rows_per_point);
  double x = pb.x_max[k] * ceiling * ceiling;
  for (std::size_t i = 0; i < m; ++i) {
    const ScalingRow& r = pb.rows[k * m + i];
    if (r.beta > 0) x = std::min(x, (ceiling * r.hi - r.gamma) / r.beta);
    if (r.beta < 0) x = std::min(x, (ceiling * r.lo - r.gamma) / r.beta);
  }
  return x > 0 ? std::sqrt(x) : 0.0;
}

// Over the grid points in [s0, s1]: the lowest (lowest = true) or highest of those speeds.
double constant_speed_cap(const ScalingProblem& pb, double s0, double s1, double ceiling, bool lowest = true) {
  double v = lowest ? kInf : 0.0;
  for (std::size_t k = 0; k < pb.s.size(); ++k) {
    if (pb.s[k] < s0 - 1e-12 || pb.s[k] > s1 + 1e-12) continue;
    const double c = constant_speed_at(pb, k, ceiling);
    v = lowest ? std::min(v, c) : std::max(v, c);
  }
  return std::isfinite(v) ? v : 0.0;
}

// Golden-section minimum of f over [a, b] (iterations steps); returns the argmin.
template <typename F>
double golden(F f, double a, double b, int iterations) {
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  for (int it = 0; it < iterations; ++it) {
    if (fc < fd) {
      b = d, d = c, fd = fc;
      c = b - g * (b - a);
      fc = f(c);
    } else {
      a = c, c = d, fc = fd;
      d = a + g * (b - a);
      fd = f(d);
    }
  }
  return fc < fd ? c : d;
}

struct LineResult {
  double T = kInf;
  SpeedProfile prof;
  PathLimits lim;
};

}  // namespace

double worst_ratio(const ScalingProblem& pb, const SpeedProfile& prof, double dt) { return ratio_over(pb, prof, 0.0, dt); }

JerkLimitedChoice choose_jerk_limited(const ScalingProblem& pb, const BlendedPath& path, double jerk, double a_max,
                                      double ceiling) {
  const double dt = 0.5e-3;
  const std::vector<double> breaks = path.breaks();
  const std::vector<bool> is_blend = path.blends();
  const std::size_t np = breaks.size();
  std::vector<double> s0(np), len(np), cap(np, 0.0);
  for (std::size_t i = 0; i < np; ++i) {
    s0[i] = breaks[i];
    len[i] = (i + 1 < np ? breaks[i + 1] : path.length()) - s0[i];
    if (is_blend[i]) cap[i] = constant_speed_cap(pb, s0[i], s0[i] + len[i], ceiling);
  }
  int evals = 0;
  // One straight piece from v_in to v_out: the fastest (v, a) that keeps the limits.
  const auto best_line = [&](std::size_t i, double v_in, double v_out) {
    LineResult best;
    const double v_lo = std::max({v_in, v_out, 1e-3});
    const double v_hi = std::max(v_lo, constant_speed_cap(pb, s0[i], s0[i] + len[i], ceiling, false));
    const auto feasible = [&](double v, double a, SpeedProfile& prof) {
      ++evals;
      try {
        prof = jerk_limited_profile(len[i], {v, a, jerk}, v_in, v_out);
      } catch (const std::runtime_error&) {
        return false;
      }
      return ratio_over(pb, prof, s0[i], dt, ceiling) <= ceiling;
    };
    // At path speed limit v: the largest feasible acceleration. From a_max
    // down by halves to a feasible one (too little acceleration can also
    // fail: a short piece entered fast cannot slow down in time), then
    // bisection between it and the last infeasible one.
    const auto at_speed = [&](double v) {  // the duration, and whether v binds
      SpeedProfile prof, ok;
      double hi = a_max, lo = 0;
      if (feasible(v, hi, ok)) {
        lo = hi;
      } else {
        for (double a = 0.5 * a_max; a > a_max / 64; a *= 0.5) {
          if (feasible(v, a, ok)) {
            lo = a;
            break;
          }
          hi = a;
        }
        if (!(lo > 0)) return std::pair{kInf, true};
        for (int it = 0; it < 8; ++it) {
          const double mid = 0.5 * (lo + hi);
          if (feasible(v, mid, prof)) lo = mid, ok = prof; else hi = mid;
        }
      }
      if (ok.duration() < best.T) best = {ok.duration(), ok, {v, lo, jerk}};
      const double peak = *std::max_element(ok.v.begin(), ok.v.end());
      return std::pair{ok.duration(), peak > 0.99 * v};
    };
    // Lower speed limits leave more torque for accelerating: try them while
    // the move gets shorter and the limit is reached at all.
    double last = kInf;
    for (double v = v_hi; v >= v_lo * 0.999; v *= 0.8) {
      const auto [T, binds] = at_speed(std::max(v_lo, v));
      if (!binds || T > last) break;
      last = T;
    }
    return best;
  };
  // All pieces for corner speeds λ · cap: the total duration and the pieces.
  std::vector<LineResult> pieces(np), best_pieces;
  double best_T = kInf, best_lambda = 0;
  const auto total = [&](double lambda) {
    double T = 0;
    for (std::size_t i = 0; i < np && std::isfinite(T); ++i) {
      if (is_blend[i]) {
        const double v = lambda * cap[i];
        if (!(v > 0)) return kInf;
        pieces[i].T = len[i] / v;
        pieces[i].lim = {v, 0, 0};
      } else {
        const double v_in = i > 0 ? lambda * cap[i - 1] : 0.0;
        const double v_out = i + 1 < np ? lambda * cap[i + 1] : 0.0;
        pieces[i] = best_line(i, v_in, v_out);
      }
      T += pieces[i].T;
    }
    if (T < best_T) {
      best_T = T;
      best_lambda = lambda;
      best_pieces = pieces;
    }
    return T;
  };
  bool blends = false;
  for (std::size_t i = 0; i < np; ++i) blends = blends || is_blend[i];
  if (blends) {
    total(1.0);
    golden(total, 0.05, 1.0, 7);
  } else {
    total(0.0);
  }
  if (!std::isfinite(best_T)) throw InfeasibleError(0, -1, "no jerk-limited profile keeps every limit along the path");
  // The pieces one after another.
  JerkLimitedChoice out;
  double t = 0;
  for (std::size_t i = 0; i < np; ++i) {
    const LineResult& p = best_pieces[i];
    if (is_blend[i]) {
      out.profile.push(t, s0[i], best_lambda * cap[i], 0.0, 0.0);
    } else {
      for (std::size_t k = 0; k + 1 < p.prof.t.size(); ++k)
        out.profile.push(t + p.prof.t[k], s0[i] + p.prof.s[k], p.prof.v[k], p.prof.a[k], p.prof.j[k]);
    }
    out.limits.push_back(p.lim);
    t += p.T;
  }
  out.profile.push(t, path.length(), 0.0, 0.0, 0.0);
  out.evaluations = evals;
  return out;
}

}  // namespace lindelta
