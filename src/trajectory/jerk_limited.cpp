#include "lindelta/trajectory/jerk_limited.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <ruckig/ruckig.hpp>
#include <stdexcept>

#include "lindelta/model/kinematics.hpp"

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

JerkTerms jerk_terms(const Robot& robot, const BlendedPath& path, const std::vector<double>& grid) {
  JerkTerms out;
  out.platform.resize(grid.size());
  out.slider.resize(grid.size());
  Data data;
  // d'' at s: the slider acceleration for Ṗ = P', P̈ = P'' (then ḋ = d' too).
  const auto d2 = [&](double s) {
    const PathPoint pp = path.eval(s);
    const Status st = kinematics(robot, data, pp.p, pp.dp, pp.ddp);
    if (st != Status::Ok)
      throw PathError(s, pp.p, st, data.chain,
                      fmt::format("at ({:.4f}, {:.4f}, {:.4f}) m: {}", pp.p.x(), pp.p.y(), pp.p.z(), to_string(st)));
    return Vec3(data.d_ddot);
  };
  for (std::size_t k = 0; k < grid.size(); ++k) {
    const double s = grid[k];
    const auto [a, b] = path.piece(s);
    const double h = std::min(1e-5, 0.25 * (b - a));
    // d''' by second-order differences that stay on this piece (P''' jumps where pieces meet).
    Vec3 d3;
    if (s - h >= a && s + h < b)
      d3 = (d2(s + h) - d2(s - h)) / (2 * h);
    else if (s + 2 * h < b)
      d3 = (-3 * d2(s) + 4 * d2(s + h) - d2(s + 2 * h)) / (2 * h);
    else
      d3 = (3 * d2(s) - 4 * d2(s - h) + d2(s - 2 * h)) / (2 * h);
    const Vec3 dd = d2(s), d1 = data.d_dot;
    const PathPoint pp = path.eval(s);
    out.platform[k] = {pp.dp, 3 * pp.ddp, pp.dddp};
    out.slider[k] = {d1, 3 * dd, d3};
  }
  return out;
}

namespace {

// The largest |row| / bound (and ṡ / its bound), and the largest jerk / limit.
struct Ratio {
  double rows = 0, jerk = 0;
};

// The jerk of the platform and of the sliders in state st, between grid
// points k and k + 1 (weight w of k + 1), over the limit.
double jerk_ratio(const JerkTerms& jt, std::size_t k, double w, const PathState& st, double jerk) {
  const double v3 = st.v * st.v * st.v, va = st.v * st.a;
  const auto at = [&](const std::array<Vec3, 3>& x) -> Vec3 { return x[0] * st.j + x[1] * va + x[2] * v3; };
  const Vec3 p = (1 - w) * at(jt.platform[k]) + w * at(jt.platform[k + 1]);
  const Vec3 d = (1 - w) * at(jt.slider[k]) + w * at(jt.slider[k + 1]);
  return std::max(p.norm(), d.cwiseAbs().maxCoeff()) / jerk;
}

// The rows' ratio in state st between grid points k and k + 1 (linear in between).
double row_ratio(const ScalingProblem& pb, std::size_t k, double w, const PathState& st) {
  const std::size_t m = static_cast<std::size_t>(pb.rows_per_point);
  const double x = st.v * st.v;
  const double xm = (1 - w) * pb.x_max[k] + w * pb.x_max[k + 1];
  double worst = std::isfinite(xm) ? std::sqrt(x / xm) : 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    const ScalingRow& r0 = pb.rows[k * m + i];
    const ScalingRow& r1 = pb.rows[(k + 1) * m + i];
    const double val =
        (1 - w) * (r0.alpha * st.a + r0.beta * x + r0.gamma) + w * (r1.alpha * st.a + r1.beta * x + r1.gamma);
    worst = std::max(worst, val >= 0 ? val / r0.hi : val / r0.lo);
  }
  return worst;
}

// The ratios of a profile of one piece that starts at s0 on the path, sampled
// every dt (rows infinite if it ever moves backwards); stops early once the
// rows' ratio is above `stop`.
Ratio ratio_over(const ScalingProblem& pb, const JerkTerms& jt, double jerk, const SpeedProfile& prof, double s0,
                 double dt, double stop = kInf) {
  const std::size_t n = pb.s.size();
  std::size_t k = static_cast<std::size_t>(std::upper_bound(pb.s.begin(), pb.s.end(), s0) - pb.s.begin());
  k = std::min(k > 0 ? k - 1 : 0, n - 2);
  Ratio worst;
  const double T = prof.duration();
  const long steps = std::max(1L, static_cast<long>(std::ceil(T / dt)));
  for (long q = 0; q <= steps; ++q) {
    // Sample inside (0, T): at() gives rest at the ends themselves.
    const double t = std::clamp(T * static_cast<double>(q) / static_cast<double>(steps), 1e-12 * T, T * (1 - 1e-12));
    const PathState st = prof.at(t);
    if (st.v < -1e-9) return {kInf, kInf};
    const double s = s0 + st.s;
    while (k + 2 < n && pb.s[k + 1] <= s) ++k;
    const double w = std::clamp((s - pb.s[k]) / (pb.s[k + 1] - pb.s[k]), 0.0, 1.0);
    worst.rows = std::max(worst.rows, row_ratio(pb, k, w, st));
    worst.jerk = std::max(worst.jerk, jerk_ratio(jt, k, w, st, jerk));
    if (worst.rows > stop) return worst;
  }
  return worst;
}

// The largest constant speed (s̈ = s⃛ = 0) at grid point k: ṡ² ≤ x_max, every
// row's β x + γ within its bounds and the jerk C ṡ³ within the limit (each
// times `ceiling`).
double constant_speed_at(const ScalingProblem& pb, const JerkTerms& jt, double jerk, std::size_t k, double ceiling) {
  const std::size_t m = static_cast<std::size_t>(pb.rows_per_point);
  double x = pb.x_max[k] * ceiling * ceiling;
  for (std::size_t i = 0; i < m; ++i) {
    const ScalingRow& r = pb.rows[k * m + i];
    if (r.beta > 0) x = std::min(x, (ceiling * r.hi - r.gamma) / r.beta);
    if (r.beta < 0) x = std::min(x, (ceiling * r.lo - r.gamma) / r.beta);
  }
  const double c = std::max(jt.platform[k][2].norm(), jt.slider[k][2].cwiseAbs().maxCoeff());
  const double v_jerk = c > 0 ? std::cbrt(ceiling * jerk / c) : kInf;
  return x > 0 ? std::min(std::sqrt(x), v_jerk) : 0.0;
}

// Golden-section minimum of f over [a, b] (iterations steps); an infinite
// value (no profile there) moves the upper end down. Returns the argmin.
template <typename F>
double golden(F f, double a, double b, int iterations) {
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  for (int it = 0; it < iterations; ++it) {
    if (fc < fd || !std::isfinite(fd)) {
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

// The search of choose_jerk_limited over the pieces of one path.
class Chooser {
 public:
  Chooser(const ScalingProblem& pb, const JerkTerms& jt, const BlendedPath& path, double jerk, double a_max,
          double ceiling);
  JerkLimitedChoice choose();

 private:
  double speed_cap(std::size_t i, bool lowest) const;
  bool feasible(std::size_t i, double v, double a, double v_in, double v_out, SpeedProfile& prof, double& j_path);
  std::pair<double, bool> at_speed(std::size_t i, double v, double v_in, double v_out, LineResult& best);
  LineResult best_line(std::size_t i, double v_in, double v_out);
  double total(double lambda);
  JerkLimitedChoice assemble() const;

  const ScalingProblem& pb_;
  const JerkTerms& jt_;
  double length_, jerk_, a_max_, ceiling_;
  static constexpr double kDt = 0.5e-3;  // [s] the checks' sampling of each candidate profile
  std::vector<double> s0_, len_, cap_, gain_;
  std::vector<bool> is_blend_;
  std::vector<int> members_;  // the path's pieces in each of ours
  std::vector<LineResult> pieces_, best_pieces_;
  double best_T_ = kInf, best_lambda_ = 0;
  int evals_ = 0;
};

Chooser::Chooser(const ScalingProblem& pb, const JerkTerms& jt, const BlendedPath& path, double jerk, double a_max,
                 double ceiling)
    : pb_(pb), jt_(jt), length_(path.length()), jerk_(jerk), a_max_(a_max), ceiling_(ceiling) {
  // The pieces as Ruckig sees them: consecutive lines (collinear legs) are one.
  const std::vector<double> breaks = path.breaks();
  const std::vector<bool> blends = path.blends();
  for (std::size_t i = 0; i < breaks.size(); ++i) {
    if (i > 0 && !blends[i] && !blends[i - 1]) {
      ++members_.back();
      continue;
    }
    s0_.push_back(breaks[i]);
    is_blend_.push_back(blends[i]);
    members_.push_back(1);
  }
  const std::size_t np = s0_.size();
  len_.resize(np);
  cap_.assign(np, 0.0);
  gain_.assign(np, 1.0);
  pieces_.resize(np);
  for (std::size_t i = 0; i < np; ++i) {
    len_[i] = (i + 1 < np ? s0_[i + 1] : length_) - s0_[i];
    if (is_blend_[i]) cap_[i] = speed_cap(i, true);
    // A slider's jerk on a line is d' s⃛ plus terms in ṡ: start from the path jerk that keeps d' s⃛ within j.
    for (std::size_t k = 0; k < pb.s.size(); ++k)
      if (pb.s[k] >= s0_[i] - 1e-12 && pb.s[k] <= s0_[i] + len_[i] + 1e-12)
        gain_[i] = std::max(gain_[i], jt.slider[k][0].cwiseAbs().maxCoeff());
  }
}

// Over the grid points of piece i: the lowest (lowest = true) or highest constant speed.
double Chooser::speed_cap(std::size_t i, bool lowest) const {
  double v = lowest ? kInf : 0.0;
  for (std::size_t k = 0; k < pb_.s.size(); ++k) {
    if (pb_.s[k] < s0_[i] - 1e-12 || pb_.s[k] > s0_[i] + len_[i] + 1e-12) continue;
    const double c = constant_speed_at(pb_, jt_, jerk_, k, ceiling_);
    v = lowest ? std::min(v, c) : std::max(v, c);
  }
  return std::isfinite(v) ? v : 0.0;
}

// Line piece i from v_in to v_out within path speed v and acceleration a: a
// path jerk j_path ≤ j that keeps every jerk within the limit (lowered while
// the terms in ṡ push a slider's jerk over it), and every row.
bool Chooser::feasible(std::size_t i, double v, double a, double v_in, double v_out, SpeedProfile& prof,
                       double& j_path) {
  double jp = jerk_ / gain_[i];
  for (int attempt = 0; attempt < 4; ++attempt) {
    ++evals_;
    try {
      prof = jerk_limited_profile(len_[i], {v, a, jp}, v_in, v_out);
    } catch (const std::runtime_error&) {
      return false;
    }
    const Ratio r = ratio_over(pb_, jt_, jerk_, prof, s0_[i], kDt, ceiling_);
    if (r.rows > ceiling_) return false;
    if (r.jerk <= ceiling_) {
      j_path = jp;
      return true;
    }
    jp *= 0.995 * ceiling_ / r.jerk;
  }
  return false;
}

// At path speed limit v: the largest feasible acceleration. From a_max down by
// halves to a feasible one (too little acceleration can also fail: a short
// piece entered fast cannot slow down in time), then bisection between it and
// the last infeasible one. Returns the duration and whether v binds.
std::pair<double, bool> Chooser::at_speed(std::size_t i, double v, double v_in, double v_out, LineResult& best) {
  SpeedProfile prof, ok;
  double hi = a_max_, lo = 0, jp = 0, j_ok = 0;
  if (feasible(i, v, hi, v_in, v_out, ok, j_ok)) {
    lo = hi;
  } else {
    for (double a = 0.5 * a_max_; a > a_max_ / 64; a *= 0.5) {
      if (feasible(i, v, a, v_in, v_out, ok, j_ok)) {
        lo = a;
        break;
      }
      hi = a;
    }
    if (!(lo > 0)) return {kInf, true};
    for (int it = 0; it < 8; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (feasible(i, v, mid, v_in, v_out, prof, jp)) lo = mid, ok = prof, j_ok = jp; else hi = mid;
    }
  }
  if (ok.duration() < best.T) best = {ok.duration(), ok, {v, lo, j_ok}};
  const double peak = *std::max_element(ok.v.begin(), ok.v.end());
  return {ok.duration(), peak > 0.99 * v};
}

// One straight piece from v_in to v_out: the fastest (v, a) that keeps the
// limits. Lower speed limits leave more torque for accelerating: try them
// while the move gets shorter and the limit is reached at all.
LineResult Chooser::best_line(std::size_t i, double v_in, double v_out) {
  LineResult best;
  const double v_lo = std::max({v_in, v_out, 1e-3});
  const double v_hi = std::max(v_lo, speed_cap(i, false));
  double last = kInf;
  for (double v = v_hi; v >= v_lo * 0.999; v *= 0.8) {
    const auto [T, binds] = at_speed(i, std::max(v_lo, v), v_in, v_out, best);
    if (!binds || T > last) break;
    last = T;
  }
  return best;
}

// All pieces for corner speeds λ · cap: the total duration (the best kept).
double Chooser::total(double lambda) {
  double T = 0;
  const std::size_t np = s0_.size();
  for (std::size_t i = 0; i < np && std::isfinite(T); ++i) {
    if (is_blend_[i]) {
      const double v = lambda * cap_[i];
      if (!(v > 0)) return kInf;
      pieces_[i].T = len_[i] / v;
      pieces_[i].lim = {v, 0, 0};
    } else {
      const double v_in = i > 0 ? lambda * cap_[i - 1] : 0.0;
      const double v_out = i + 1 < np ? lambda * cap_[i + 1] : 0.0;
      pieces_[i] = best_line(i, v_in, v_out);
    }
    T += pieces_[i].T;
  }
  if (T < best_T_) {
    best_T_ = T;
    best_lambda_ = lambda;
    best_pieces_ = pieces_;
  }
  return T;
}

// The pieces one after another.
JerkLimitedChoice Chooser::assemble() const {
  JerkLimitedChoice out;
  double t = 0;
  for (std::size_t i = 0; i < s0_.size(); ++i) {
    const LineResult& p = best_pieces_[i];
    if (is_blend_[i]) {
      out.profile.push(t, s0_[i], best_lambda_ * cap_[i], 0.0, 0.0);
    } else {
      for (std::size_t k = 0; k + 1 < p.prof.t.size(); ++k)
        out.profile.push(t + p.prof.t[k], s0_[i] + p.prof.s[k], p.prof.v[k], p.prof.a[k], p.prof.j[k]);
    }
    out.limits.insert(out.limits.end(), static_cast<std::size_t>(members_[i]), p.lim);
    t += p.T;
  }
  out.profile.push(t, length_, 0.0, 0.0, 0.0);
  out.evaluations = evals_;
  return out;
}

// Corner speeds: the largest common fraction λ ≤ 1 (of each corner's largest
// constant speed) with a profile at all — short lines entered and left fast
// need more jerk than a low limit gives — then the shortest move below it.
JerkLimitedChoice Chooser::choose() {
  if (std::none_of(is_blend_.begin(), is_blend_.end(), [](bool b) { return b; })) {
    total(0.0);
  } else {
    double hi = 1.0;
    while (!std::isfinite(total(hi)) && hi > 1e-3) hi *= 0.7;
    golden([this](double l) { return total(l); }, 0.05 * hi, std::min(1.0, hi / 0.7), 7);
  }
  if (!std::isfinite(best_T_)) throw InfeasibleError(0, -1, "no jerk-limited profile keeps every limit along the path");
  return assemble();
}

}  // namespace

JerkLimitedChoice choose_jerk_limited(const ScalingProblem& pb, const JerkTerms& jt, const BlendedPath& path,
                                      double jerk, double a_max, double ceiling) {
  if (jt.platform.size() != pb.s.size() || jt.slider.size() != pb.s.size())
    throw std::invalid_argument("choose_jerk_limited: the jerk terms are not on the problem's grid");
  if (!(jerk > 0) || !std::isfinite(jerk)) throw std::invalid_argument("choose_jerk_limited: jerk must be > 0");
  return Chooser(pb, jt, path, jerk, a_max, ceiling).choose();
}

}  // namespace lindelta
