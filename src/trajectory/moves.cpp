#include "lindelta/trajectory/moves.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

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

// "move 2 (line 5, to [0.1, 0, -0.9]): at (0.1000, 0.0000, -0.9000) m"
std::string at_point(const std::vector<Move>& moves, int k, const Vec3& p) {
  return fmt::format("{}: at ({:.4f}, {:.4f}, {:.4f}) m", describe(moves, k), p.x(), p.y(), p.z());
}

// Whether the path turns back at b (from a through b to c): no blend can pass that.
bool reverses(const Vec3& a, const Vec3& b, const Vec3& c) {
  return (b - a).normalized().dot((c - b).normalized()) < -1 + 1e-6;
}

struct Pending {
  std::vector<Vec3> points;
  std::vector<double> blend;
  std::vector<int> move;  // the move each leg belongs to (legs = points − 1)
};

// A run planned: its path, time scaling and the jerk-limited profile's choices.
struct Scaled {
  std::shared_ptr<const TimeScaledPath> motion;
  SpeedProfile prof;
  std::vector<PathLimits> jerk_limits;
};

// A rest-to-rest run already planned (pick-and-place repeats the same two):
// the same points and blends give the same path and scaling, so a repeated
// run shares them instead of planning (and holding) them again; only its
// samples at the new start time are checked again.
struct PlannedRun {
  std::vector<Vec3> points;
  std::vector<double> blend;
  std::shared_ptr<const BlendedPath> path;
  Scaled scaled;
  double margin = 0;
};
constexpr std::size_t kPlannedRunsKept = 16;

// The sample of a run nearest to a limit (the ratio), and beyond it what it is.
struct Worst {
  double ratio = 0;
  int move = 0;
  Vec3 point = Vec3::Zero();
  LimitKind kind = LimitKind::None;
  std::string what;
};

void check_options(const Vec3& start, const MovePlanOptions& opt) {
  try {
    validate(opt.limits);
  } catch (const std::invalid_argument& e) {
    throw MoveError(0, start, e.what());
  }
  if (!(opt.margin >= 0 && opt.margin < 0.5)) throw MoveError(0, start, "margin must be in [0, 0.5)");
  if (opt.profile == Profile::JerkLimited && !(opt.jerk > 0 && std::isfinite(opt.jerk)))
    throw MoveError(0, start, "jerk must be finite and > 0");
  if (!(opt.check_rate > 0 && std::isfinite(opt.check_rate))) throw MoveError(0, start, "check rate must be > 0");
  if (!start.allFinite()) throw MoveError(0, start, "start pose is not finite");
}

void check_move(const std::vector<Move>& moves, int k) {
  const Move& m = moves[static_cast<std::size_t>(k)];
  if (!m.to.allFinite()) throw MoveError(k + 1, m.to, fmt::format("{}: target is not finite", describe(moves, k)));
  if (!(m.blend >= 0) || !std::isfinite(m.blend))
    throw MoveError(k + 1, m.to, fmt::format("{}: blend must be >= 0", describe(moves, k)));
  if (!(m.dwell >= 0) || !std::isfinite(m.dwell))
    throw MoveError(k + 1, m.to, fmt::format("{}: dwell must be >= 0", describe(moves, k)));
}

}  // namespace

// Adds the moves one by one; each rest-to-rest run of them is planned as one
// blended path when it closes.
class MovePlanner {
 public:
  MovePlanner(const Robot& robot, const Vec3& start, const std::vector<Move>& moves, const MovePlanOptions& opt,
              std::optional<double> payload);
  MovePlan plan();

 private:
  void check_reachable() const;
  void add(int k);
  void close_run();
  std::shared_ptr<const BlendedPath> make_path() const;
  Scaled scale(const std::shared_ptr<const BlendedPath>& path, double margin) const;
  Worst check(const Scaled& sc, const BlendedPath& path) const;
  void set_spans(const BlendedPath& path, const Scaled& sc);
  int move_of(const BlendedPath& path, double s) const { return run_.move[static_cast<std::size_t>(path.leg(s))]; }

  Robot robot_;
  const std::vector<Move>& moves_;
  const MovePlanOptions& opt_;
  MovePlan plan_;
  double t_ = 0;
  Vec3 at_;
  Pending run_;
  std::vector<PlannedRun> planned_;
};

MovePlanner::MovePlanner(const Robot& robot, const Vec3& start, const std::vector<Move>& moves,
                         const MovePlanOptions& opt, std::optional<double> payload)
    : robot_(robot), moves_(moves), opt_(opt), at_(start) {
  check_options(start, opt);
  if (payload) robot_.m_load = *payload;
  plan_.moves_ = moves;
  plan_.start_ = start;
  plan_.payload_ = robot_.m_load;
  plan_.profile_ = opt.profile;
  plan_.spans_.resize(moves.size());
  run_.points.push_back(start);
  run_.blend.push_back(0);
}

// The start and every point the robot stops at, before any path is planned:
// a point out of reach is named as the user wrote it.
void MovePlanner::check_reachable() const {
  SampleChecker chk(robot_, opt_.limits, opt_.check_rate);
  TrajectoryPoint rest;
  for (std::size_t k = 0; k < moves_.size(); ++k) {
    const Move& m = moves_[k];
    const bool stops = !(m.blend > 0) || m.dwell > 0 || k + 1 == moves_.size();
    check_move(moves_, static_cast<int>(k));
    rest.p = m.to;
    if (stops && chk.check(rest, false).kind == LimitKind::Model)
      throw MoveError(static_cast<int>(k) + 1, m.to, at_point(moves_, static_cast<int>(k), m.to) + ": " + chk.describe());
  }
  rest.p = plan_.start_;
  if (chk.check(rest, false).kind == LimitKind::Model)
    throw MoveError(0, rest.p, fmt::format("the start ({:.4f}, {:.4f}, {:.4f}) m: {}", rest.p.x(), rest.p.y(),
                                           rest.p.z(), chk.describe()));
}

MovePlan MovePlanner::plan() {
  check_reachable();
  for (std::size_t k = 0; k < moves_.size(); ++k) add(static_cast<int>(k));
  close_run();
  plan_.duration_ = t_;
  return std::move(plan_);
}

void MovePlanner::add(int k) {
  const Move& m = moves_[static_cast<std::size_t>(k)];
  MoveSpan& sp = plan_.spans_[static_cast<std::size_t>(k)];
  if ((m.to - at_).norm() < 1e-9) {
    // No motion: the pending run stops here, then this move is its dwell.
    close_run();
    sp.begin = sp.arrive = t_;
    t_ += m.dwell;
    sp.end = t_;
    return;
  }
  // A blended corner where the path turns back (stacking: up, then down
  // again) is a stop: no blend can pass it.
  const std::size_t n = run_.points.size();
  if (n >= 2 && reverses(run_.points[n - 2], run_.points[n - 1], m.to)) close_run();
  run_.points.push_back(m.to);
  run_.blend.push_back(m.blend);
  run_.move.push_back(k);
  at_ = m.to;
  if (!(m.blend > 0) || m.dwell > 0 || static_cast<std::size_t>(k) + 1 == moves_.size()) {
    close_run();
    t_ += m.dwell;
    sp.end = t_;
  }
}

std::shared_ptr<const BlendedPath> MovePlanner::make_path() const {
  try {
    return std::make_shared<const BlendedPath>(run_.points, run_.blend);
  } catch (const std::invalid_argument& e) {
    const int k = run_.move.front();
    throw MoveError(k + 1, run_.points.back(), fmt::format("{}: {}", describe(moves_, k), e.what()));
  }
}

// Plans and checks the pending run of moves as one rest-to-rest path starting
// at t_. It is planned inside the limits by `margin`; if a sample of the exact
// model still exceeds one (between grid points, where the path bends
// fastest), it is planned again that much further inside.
void MovePlanner::close_run() {
  if (run_.points.size() < 2) return;
  run_.blend.back() = 0;
  const PlannedRun* same = nullptr;
  for (const PlannedRun& p : planned_)
    if (p.points == run_.points && p.blend == run_.blend) same = &p;
  const std::shared_ptr<const BlendedPath> path = same ? same->path : make_path();
  double margin = same ? same->margin : opt_.margin;
  Scaled sc;
  for (int attempt = 0;; ++attempt) {
    sc = attempt == 0 && same ? same->scaled : scale(path, margin);
    const Worst w = check(sc, *path);
    if (w.ratio <= 1.0) break;
    if (attempt == 3 || !is_limit(w.kind)) throw MoveError(w.move + 1, w.point, w.what, w.kind);
    margin = std::min(0.45, margin + (w.ratio - 1.0) + 0.002);
  }
  set_spans(*path, sc);
  if (!same || same->scaled.motion != sc.motion) {
    if (planned_.size() == kPlannedRunsKept) planned_.erase(planned_.begin());
    planned_.push_back(PlannedRun{run_.points, run_.blend, path, sc, margin});
  }
  MovePlan::Segment seg;
  seg.t0 = t_;
  seg.first = run_.move.front();
  seg.last = run_.move.back();
  seg.jerk_limits = sc.jerk_limits;
  seg.motion = sc.motion;
  t_ += seg.motion->duration();
  plan_.segments_.push_back(std::move(seg));
  run_.points.assign(1, run_.points.back());
  run_.blend.assign(1, 0.0);
  run_.move.clear();
}

Scaled MovePlanner::scale(const std::shared_ptr<const BlendedPath>& path, double margin) const {
  const bool jerk_limited = opt_.profile == Profile::JerkLimited;
  const std::vector<double> grid = default_grid(*path);
  ScalingProblem pb;
  JerkTerms jt;
  try {
    pb = torque_problem(robot_, *path, inside(opt_.limits, margin), grid);
    if (jerk_limited) jt = jerk_terms(robot_, *path, grid);
  } catch (const PathError& e) {
    const int k = move_of(*path, e.s);
    throw MoveError(k + 1, e.point, fmt::format("{}: {}", describe(moves_, k), e.what()));
  }
  Scaled sc;
  try {
    sc.prof = solve_time_optimal(pb);
    if (jerk_limited) {
      double a_max = 0;
      for (double a : sc.prof.a) a_max = std::max(a_max, std::abs(a));
      JerkLimitedChoice jl = choose_jerk_limited(pb, jt, *path, opt_.jerk * (1 - margin), 1.2 * a_max, 1.0);
      sc.prof = std::move(jl.profile);
      sc.jerk_limits = std::move(jl.limits);
    }
  } catch (const InfeasibleError& e) {
    const int k = move_of(*path, e.s);
    const PathPoint pp = path->eval(e.s);
    throw MoveError(k + 1, pp.p, at_point(moves_, k, pp.p) + ": " + e.what(),
                    e.row >= 3 && e.row < 6 ? LimitKind::Acceleration : LimitKind::Torque);
  }
  sc.motion = std::make_shared<const TimeScaledPath>(path, sc.prof, robot_.m_load, "moves");
  return sc;
}

// Every sample the run will take (t = q / check_rate of the whole plan)
// against the exact model and the limits themselves (the jerk too for a
// jerk-limited profile: the difference from the sample before, at rest
// before the run starts).
Worst MovePlanner::check(const Scaled& sc, const BlendedPath& path) const {
  const double rate = opt_.check_rate;
  SampleChecker chk(robot_, opt_.limits, rate, opt_.profile == Profile::JerkLimited ? opt_.jerk : 0.0);
  const TimeScaledPath& m = *sc.motion;
  const long q0 = static_cast<long>(std::ceil(t_ * rate - 1e-9));
  const long q1 = static_cast<long>(std::floor((t_ + m.duration()) * rate + 1e-9));
  Worst w;
  chk.check(m.sample(0.0), false);
  for (long q = q0; q <= q1; ++q) {
    const double tq = std::clamp(static_cast<double>(q) / rate - t_, 0.0, m.duration());
    const LimitCheck& c = chk.check(m.sample(tq));
    if (c.ratio <= w.ratio) continue;
    // Formatted only beyond a limit: the check runs over every sample of every repetition.
    const int k = move_of(path, sc.prof.at(tq).s);
    const Vec3& p = chk.sample().ref.p;
    w = {c.ratio, k, p, c.kind, c.exceeded() ? at_point(moves_, k, p) + ": " + chk.describe() : std::string()};
    if (c.kind == LimitKind::Model) break;
  }
  return w;
}

// Each move's span: its legs end where the path's next leg begins.
void MovePlanner::set_spans(const BlendedPath& path, const Scaled& sc) {
  const std::vector<double> breaks = path.breaks();
  for (std::size_t j = 0; j < run_.move.size(); ++j) {
    double s_end = path.length();
    for (double b : breaks)
      if (path.leg(b) > static_cast<int>(j)) {
        s_end = b;
        break;
      }
    MoveSpan& sp = plan_.spans_[static_cast<std::size_t>(run_.move[j])];
    sp.begin = j == 0 ? t_ : plan_.spans_[static_cast<std::size_t>(run_.move[j - 1])].end;
    sp.arrive = j + 1 == run_.move.size() ? t_ + sc.motion->duration() : t_ + time_at(sc.prof, s_end);
    sp.end = sp.arrive;
  }
}

MovePlan plan_moves(const Robot& robot, const Vec3& start, const std::vector<Move>& moves, const MovePlanOptions& opt,
                    std::optional<double> payload) {
  return MovePlanner(robot, start, moves, opt, payload).plan();
}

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
