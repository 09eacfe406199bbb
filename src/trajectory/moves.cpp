#include "lindelta/trajectory/moves.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "lindelta/trajectory/torque_sample.hpp"

namespace lindelta {

const char* to_string(Profile p) noexcept { return p == Profile::TimeOptimal ? "time-optimal" : "jerk-limited"; }

std::string describe(const std::vector<Move>& moves, int k) {
  if (k < 0 || k >= static_cast<int>(moves.size())) return "the moves";
  const Move& m = moves[static_cast<std::size_t>(k)];
  const std::string where = m.line > 0 ? fmt::format("line {}, ", m.line) : "";
  return fmt::format("move {} ({}to [{:.4g}, {:.4g}, {:.4g}])", k + 1, where, m.to.x(), m.to.y(), m.to.z());
}

namespace {

// The time at which s(t) reaches s (s(t) never decreases).
double time_at(const SpeedProfile& p, double s) {
  double lo = 0, hi = p.duration();
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (p.at(mid).s < s) lo = mid; else hi = mid;
  }
  return hi;
}

ScalingLimits inside(const ScalingLimits& l, double margin) {
  ScalingLimits s = l;
  s.torque *= 1 - margin;
  s.slider_velocity *= 1 - margin;
  s.slider_acceleration *= 1 - margin;
  return s;
}

struct Pending {
  std::vector<Vec3> points;
  std::vector<double> blend;
  std::vector<int> move;  // the move each leg belongs to (legs = points − 1)
};

// A rest-to-rest run already planned (pick-and-place repeats the same two):
// the same points and blends give the same path and scaling, so a repeated
// run shares them instead of planning (and holding) them again; only its
// samples at the new start time are checked again.
struct PlannedRun {
  std::vector<Vec3> points;
  std::vector<double> blend;
  std::shared_ptr<const BlendedPath> path;
  std::shared_ptr<const TimeScaledPath> motion;
  SpeedProfile prof;
  std::vector<PathLimits> jerk_limits;
  double margin = 0;
};
constexpr std::size_t kPlannedRunsKept = 16;

}  // namespace

int MovePlan::move_at(double t) const noexcept {
  if (spans_.empty()) return 0;
  // The first move whose span ends after t.
  const auto it = std::upper_bound(spans_.begin(), spans_.end(), t,
                                   [](double x, const MoveSpan& s) { return x < s.end; });
  return it == spans_.end() ? static_cast<int>(spans_.size()) - 1 : static_cast<int>(it - spans_.begin());
}

std::string MovePlan::part(double t) const { return describe(moves_, move_at(t)); }

std::string MovePlan::part_name(int index) const { return describe(moves_, index); }

TrajectoryPoint MovePlan::sample(double t) const noexcept {
  TrajectoryPoint pt;
  pt.p = start_;
  if (!segments_.empty()) {
    const auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                                     [](double x, const Segment& s) { return x < s.t0; });
    if (it != segments_.begin()) {
      const Segment& seg = *(it - 1);
      pt = seg.motion->sample(t - seg.t0);  // after its end: at rest there (a dwell)
    }
  }
  pt.t = t;
  return pt;
}

MovePlan plan_moves(const Robot& robot_in, const Vec3& start, const std::vector<Move>& moves,
                    const MovePlanOptions& opt, std::optional<double> payload) {
  const ScalingLimits& L = opt.limits;
  if (!(L.torque.minCoeff() > 0) || !(L.slider_velocity > 0) || !(L.slider_acceleration > 0) || !L.torque.allFinite() ||
      !std::isfinite(L.slider_velocity) || !std::isfinite(L.slider_acceleration))
    throw MoveError(0, start, "limits must be finite and > 0");
  if (!(opt.margin >= 0 && opt.margin < 0.5)) throw MoveError(0, start, "margin must be in [0, 0.5)");
  if (opt.profile == Profile::JerkLimited && !(opt.jerk > 0 && std::isfinite(opt.jerk)))
    throw MoveError(0, start, "jerk must be finite and > 0");
  if (!start.allFinite()) throw MoveError(0, start, "start pose is not finite");
  Robot robot = robot_in;
  if (payload) robot.m_load = *payload;

  MovePlan plan;
  plan.moves_ = moves;
  plan.start_ = start;
  plan.payload_ = payload ? payload : std::optional<double>(robot.m_load);
  plan.profile_ = opt.profile;
  plan.spans_.resize(moves.size());
  const auto name = [&](int k) { return describe(moves, k); };

  double t = 0;
  Vec3 at = start;
  Pending run;
  run.points.push_back(start);
  run.blend.push_back(0);
  std::vector<PlannedRun> planned;

  // Plans the pending run of moves as one rest-to-rest path starting at t.
  const auto close_run = [&]() {
    if (run.points.size() < 2) return;
    run.blend.back() = 0;
    const PlannedRun* same = nullptr;
    for (const PlannedRun& p : planned)
      if (p.points == run.points && p.blend == run.blend) same = &p;
    std::shared_ptr<const BlendedPath> path;
    if (same) {
      path = same->path;
    } else {
      try {
        path = std::make_shared<const BlendedPath>(run.points, run.blend);
      } catch (const std::invalid_argument& e) {
        throw MoveError(run.move.front() + 1, run.points.back(), fmt::format("{}: {}", name(run.move.front()), e.what()));
      }
    }
    const auto move_of = [&](double s) { return run.move[static_cast<std::size_t>(path->leg(s))]; };
    MovePlan::Segment seg;
    seg.t0 = t;
    seg.first = run.move.front();
    seg.last = run.move.back();
    // Plan inside the limits by `margin`; if a sample of the exact model still
    // exceeds one (between grid points, where the path bends fastest), plan
    // again that much further inside.
    double margin = same ? same->margin : opt.margin;
    std::shared_ptr<const TimeScaledPath> motion;
    SpeedProfile prof;
    for (int attempt = 0;; ++attempt) {
      if (attempt == 0 && same) {
        motion = same->motion;
        prof = same->prof;
        seg.jerk_limits = same->jerk_limits;
      } else {
        ScalingProblem pb;
        try {
          pb = torque_problem(robot, *path, inside(L, margin), default_grid(*path));
        } catch (const PathError& e) {
          const int k = move_of(e.s);
          throw MoveError(k + 1, e.point, fmt::format("{}: {}", name(k), e.what()));
        }
        try {
          prof = solve_time_optimal(pb);
          if (opt.profile == Profile::JerkLimited) {
            double a_max = 0;
            for (double a : prof.a) a_max = std::max(a_max, std::abs(a));
            JerkLimitedChoice jl = choose_jerk_limited(pb, *path, opt.jerk, 1.2 * a_max, 1.0);
            prof = std::move(jl.profile);
            seg.jerk_limits = std::move(jl.limits);
          }
        } catch (const InfeasibleError& e) {
          const int k = move_of(e.s);
          const PathPoint pp = path->eval(e.s);
          throw MoveError(k + 1, pp.p, fmt::format("{}: at ({:.4f}, {:.4f}, {:.4f}) m: {}", name(k), pp.p.x(), pp.p.y(),
                                                   pp.p.z(), e.what()));
        }
        motion = std::make_shared<const TimeScaledPath>(path, prof, robot.m_load, "moves");
      }
      // Every sample the run will take (t = q / check_rate of the whole plan)
      // against the exact model and the limits themselves.
      Data data;
      TorqueSample smp;
      double worst = 0;
      std::string violation;
      int violation_move = 0;
      Vec3 violation_point = Vec3::Zero();
      const long q0 = static_cast<long>(std::ceil(t * opt.check_rate - 1e-9));
      const long q1 = static_cast<long>(std::floor((t + motion->duration()) * opt.check_rate + 1e-9));
      for (long q = q0; q <= q1; ++q) {
        const double tq = std::clamp(q / opt.check_rate - t, 0.0, motion->duration());
        const Status st = evaluate(robot, data, motion->sample(tq), smp);
        const int k = move_of(prof.at(tq).s);
        const Vec3& p = smp.ref.p;
        // Formatted only for a message: the check runs over every sample of every repetition.
        const auto head = [&] { return fmt::format("{}: at ({:.4f}, {:.4f}, {:.4f}) m", name(k), p.x(), p.y(), p.z()); };
        if (st != Status::Ok)
          throw MoveError(k + 1, p, fmt::format("{}: {}{}", head(), to_string(st),
                                                data.chain >= 0 ? fmt::format(" (chain {})", data.chain + 1) : ""));
        for (int i = 0; i < 3; ++i) {
          const double r[3] = {std::abs(smp.tau[i]) / L.torque[i], std::abs(smp.d_dot[i]) / L.slider_velocity,
                               std::abs(smp.d_ddot[i]) / L.slider_acceleration};
          for (int c = 0; c < 3; ++c) {
            if (r[c] <= worst) continue;
            worst = r[c];
            violation_move = k;
            violation_point = p;
            if (worst > 1.0)
              violation = c == 0   ? fmt::format("{}: motor {} torque {:.4f} N·m > limit {} N·m", head(), i + 1,
                                                  std::abs(smp.tau[i]), L.torque[i])
                        : c == 1 ? fmt::format("{}: slider {} speed {:.4f} m/s > limit {} m/s", head(), i + 1,
                                                  std::abs(smp.d_dot[i]), L.slider_velocity)
                                 : fmt::format("{}: slider {} acceleration {:.3f} m/s² > limit {} m/s²", head(), i + 1,
                                                  std::abs(smp.d_ddot[i]), L.slider_acceleration);
          }
        }
      }
      if (worst <= 1.0) break;
      if (attempt == 3) throw MoveError(violation_move + 1, violation_point, violation);
      margin = std::min(0.45, margin + (worst - 1.0) + 0.002);
    }
    // Each move's span: its legs end where the path's next leg begins.
    const std::vector<double> breaks = path->breaks();
    for (std::size_t j = 0; j < run.move.size(); ++j) {
      double s_end = path->length();
      for (double b : breaks)
        if (path->leg(b) > static_cast<int>(j)) {
          s_end = b;
          break;
        }
      MoveSpan& sp = plan.spans_[static_cast<std::size_t>(run.move[j])];
      sp.begin = j == 0 ? t : plan.spans_[static_cast<std::size_t>(run.move[j - 1])].end;
      sp.arrive = j + 1 == run.move.size() ? t + motion->duration() : t + time_at(prof, s_end);
      sp.end = sp.arrive;
    }
    if (!same || same->motion != motion) {
      if (planned.size() == kPlannedRunsKept) planned.erase(planned.begin());
      planned.push_back(PlannedRun{run.points, run.blend, path, motion, prof, seg.jerk_limits, margin});
    }
    seg.motion = std::move(motion);
    t += seg.motion->duration();
    plan.segments_.push_back(std::move(seg));
    run.points.assign(1, run.points.back());
    run.blend.assign(1, 0.0);
    run.move.clear();
  };

  for (std::size_t k = 0; k < moves.size(); ++k) {
    const Move& m = moves[k];
    const int ki = static_cast<int>(k);
    if (!m.to.allFinite()) throw MoveError(ki + 1, m.to, fmt::format("{}: target is not finite", name(ki)));
    if (!(m.blend >= 0) || !std::isfinite(m.blend))
      throw MoveError(ki + 1, m.to, fmt::format("{}: blend must be >= 0", name(ki)));
    if (!(m.dwell >= 0) || !std::isfinite(m.dwell))
      throw MoveError(ki + 1, m.to, fmt::format("{}: dwell must be >= 0", name(ki)));
    if ((m.to - at).norm() < 1e-9) {
      // No motion: the pending run stops here, then this move is its dwell.
      close_run();
      MoveSpan& sp = plan.spans_[k];
      sp.begin = sp.arrive = t;
      t += m.dwell;
      sp.end = t;
      continue;
    }
    run.points.push_back(m.to);
    run.blend.push_back(m.blend);
    run.move.push_back(ki);
    at = m.to;
    const bool stop = !(m.blend > 0) || m.dwell > 0 || k + 1 == moves.size();
    if (stop) {
      close_run();
      MoveSpan& sp = plan.spans_[k];
      t += m.dwell;
      sp.end = t;
    }
  }
  close_run();
  plan.duration_ = t;
  return plan;
}

std::vector<Move> pick_place_moves(const PickPlace& pp) {
  if (!pp.pick.allFinite() || !pp.place.allFinite()) throw std::invalid_argument("pick and place must be finite");
  if (!(pp.lift > 0) || !std::isfinite(pp.lift)) throw std::invalid_argument("lift must be > 0");
  if (pp.cycles < 1) throw std::invalid_argument("cycles must be >= 1");
  const double blend = pp.blend >= 0 ? pp.blend : 0.5 * pp.lift;
  const Vec3 up(0, 0, pp.lift);
  std::vector<Move> out;
  for (int c = 0; c < pp.cycles; ++c) {
    out.push_back({pp.pick + up, blend, 0, 0});
    out.push_back({pp.place + up, blend, 0, 0});
    out.push_back({pp.place, 0, pp.dwell, 0});
    out.push_back({pp.place + up, blend, 0, 0});
    out.push_back({pp.pick + up, blend, 0, 0});
    out.push_back({pp.pick, 0, pp.dwell, 0});
  }
  return out;
}

}  // namespace lindelta
