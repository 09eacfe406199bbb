#include "lindelta/control/motion_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace lindelta {

std::string MotionViolation::message() const {
  return fmt::format("commanded motion fails at t = {:.4f} s ({}): {}", t, segment, what);
}

namespace {

std::string segment_of(const Trajectory& m, double t) {
  std::string part = m.part(t);
  return part.empty() ? std::string(m.name()) : part;
}

// How many samples between two polls of the cancel hook (~1 ms of work).
constexpr long kCancelPollSamples = 4096;

// The samples [from, to) that repeat samples already checked: everything of a
// repeating trajectory after its first period and the step into the second.
struct Repeats {
  long from = 0, to = 0;
};
Repeats repeated_samples(const Trajectory& m, double rate) {
  const Repetition r = m.repetition();
  if (r.count < 2 || !(r.period > 0)) return {};
  const double per = r.period * rate;
  const long n = std::lround(per);
  if (n < 1 || std::abs(per - static_cast<double>(n)) > 1e-6) return {};  // not whole: each sample is its own
  const long r0 = static_cast<long>(std::ceil(r.first * rate - 1e-9));
  const long r1 = static_cast<long>(std::ceil((r.first + static_cast<double>(r.count) * r.period) * rate - 1e-9));
  return {r0 + n + 1, r1 - 1};
}

std::optional<MotionViolation> check_range(const Robot& robot, const Trajectory& motion, double rate,
                                           const MotionLimits& limits, double t0, double t1,
                                           const PlanCancel& cancel, bool include_end = false) {
  // The samples k / rate in [t0, t1) (or [t0, t1]), the same grid the run uses.
  // Before any conversion to an integer: an absurd duration is refused, not wrapped.
  if (!(std::isfinite(t0) && std::isfinite(t1) && std::abs(t0 * rate) < 1e10 && std::abs(t1 * rate) < 1e10))
    return MotionViolation{t0, LimitKind::Duration, -1,
                           fmt::format("[{:.6g}, {:.6g}] s at {:.6g} Hz is not a finite span of at most 1e10 samples",
                                       t0, t1, rate),
                           std::string(motion.name())};
  SampleChecker check(robot, limits, rate);
  const Repeats skip = repeated_samples(motion, rate);
  const long k0 = static_cast<long>(std::ceil(t0 * rate - 1e-9));
  const long k1 = include_end ? static_cast<long>(std::floor(t1 * rate + 1e-9)) + 1
                              : static_cast<long>(std::ceil(t1 * rate - 1e-9));
  long done = 0;
  for (long k = k0; k < k1; ++k, ++done) {
    if (k >= skip.from && k < skip.to) k = skip.to;
    if (k >= k1) break;
    if (cancel && done % kCancelPollSamples == 0 && cancel()) throw PlanCancelled();
    const double t = static_cast<double>(k) / rate;
    const LimitCheck& c = check.check(motion.sample(t), false);
    if (c.exceeded()) return MotionViolation{t, c.kind, c.axis, check.describe(), segment_of(motion, t)};
  }
  return std::nullopt;
}

}  // namespace

std::optional<MotionViolation> check_motion(const Robot& robot, const Trajectory& motion, double rate,
                                            const MotionLimits& limits, const PlanCancel& cancel) {
  return check_range(robot, motion, rate, limits, 0.0, motion.duration(), cancel, true);
}

namespace {

// The approach from rest at `start` to the entry point: long enough for the
// approach speed, longer while a limit (not the model) is exceeded.
std::optional<MotionViolation> plan_approach(const Robot& robot, const Vec3& start, Motion& m, double rate,
                                             const MotionLimits& limits, const PlanCancel& cancel) {
  TrajectoryPoint rest, entry_point;
  rest.p = start;
  entry_point.p = m.entry.c[0];
  // A rest-to-rest quintic peaks at 1.875× its mean speed; if a limit is still
  // exceeded, take longer. None is needed if the path begins where the robot is.
  const double dist = (entry_point.p - start).norm();
  double T = dist < 1e-9 ? 0.0 : std::max(0.5, 1.875 * dist / limits.approach_speed);
  std::optional<MotionViolation> v;
  for (int attempt = 0; attempt < 6; ++attempt, T *= 1.5) {
    m.approach = make_quintic(rest, entry_point, T);
    v = check_range(robot, m, rate, limits, 0.0, m.t_entry(), cancel);
    if (!v || !is_limit(v->kind)) break;  // within the limits, or not a matter of time (unreachable etc.)
  }
  return v;
}

// The shortest stop from the path's end state that keeps every limit (longer
// stops travel further); none for a path that ends at rest.
std::optional<MotionViolation> plan_stop(const Robot& robot, Motion& m, double rate, const MotionLimits& limits,
                                         const PlanCancel& cancel) {
  const TrajectoryPoint last = m.path->sample(m.path_duration);
  if (last.v.norm() + last.a.norm() < 1e-12) {
    m.stop = make_stop(last, 0.0);
    return check_range(robot, m, rate, limits, m.t_stop(), m.t_end(), cancel, true);
  }
  std::optional<MotionViolation> v;
  for (double Ts = 0.1; Ts <= 2.0 + 1e-9; Ts += 0.05) {
    m.stop = make_stop(last, Ts);
    v = check_range(robot, m, rate, limits, m.t_stop(), m.t_end(), cancel, true);
    if (!v) break;
  }
  return v;
}

}  // namespace

Motion plan_motion(const Robot& robot, const Vec3& start, std::shared_ptr<const Trajectory> path, double duration,
                   double rate, const MotionLimits& limits, const PlanCancel& cancel) {
  if (!start.allFinite()) throw MotionError({0, LimitKind::Model, -1, "start pose is not finite", "approach"});
  if (!path) throw std::invalid_argument("plan_motion: no path");
  if (duration < 0) duration = path->duration();
  Motion m;
  m.path = std::move(path);
  m.path_duration = duration;
  // Enter the path from rest over 0.5 s (longer if the path starts fast), so
  // the approach itself is a plain rest-to-rest move. A path that starts at
  // rest is entered directly.
  const TrajectoryPoint first = m.path->sample(0.0);
  const bool starts_at_rest = first.v.norm() + first.a.norm() < 1e-12;
  m.entry = make_entry(first, starts_at_rest ? 0.0 : std::max(0.5, 2.0 * first.v.norm() / 0.5));
  std::optional<MotionViolation> v = plan_approach(robot, start, m, rate, limits, cancel);
  if (!v) v = check_range(robot, m, rate, limits, m.t_entry(), m.t_path(), cancel);
  if (!v) v = check_range(robot, m, rate, limits, m.t_path(), m.t_stop(), cancel);
  if (!v) v = plan_stop(robot, m, rate, limits, cancel);
  if (v) throw MotionError(*v);
  return m;
}

}  // namespace lindelta
