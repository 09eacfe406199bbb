#include "lindelta/control/motion_check.hpp"

#include <fmt/format.h>

#include <cmath>

#include "lindelta/trajectory/torque_sample.hpp"

namespace lindelta {

std::string MotionViolation::message() const {
  std::string where = chain >= 0 ? fmt::format(", chain {}", chain + 1) : "";
  return fmt::format("commanded motion fails at t = {:.4f} s ({}){}: {}", t, segment, where, what);
}

namespace {

std::string segment_of(const Trajectory& m, double t) {
  std::string part = m.part(t);
  return part.empty() ? std::string(m.name()) : part;
}

// How many samples between two polls of the cancel hook (~1 ms of work).
constexpr long kCancelPollSamples = 4096;

std::optional<MotionViolation> check_range(const Robot& robot, const Trajectory& motion, double rate,
                                           const MotionLimits& limits, const Vec3& tau_max, double t0,
                                           double t1, const PlanCancel& cancel, bool include_end = false) {
  // The samples k / rate in [t0, t1) (or [t0, t1]), the same grid the run uses.
  // Before any conversion to an integer: an absurd duration is refused, not wrapped.
  if (!(std::isfinite(t0) && std::isfinite(t1) && std::abs(t0 * rate) < 1e10 && std::abs(t1 * rate) < 1e10))
    return MotionViolation{t0, -1, std::string(motion.name()),
                           fmt::format("[{:.6g}, {:.6g}] s at {:.6g} Hz is not a finite span of at most 1e10 samples",
                                       t0, t1, rate)};
  Data data;
  TorqueSample s;
  const long k0 = static_cast<long>(std::ceil(t0 * rate - 1e-9));
  const long k1 = include_end ? static_cast<long>(std::floor(t1 * rate + 1e-9)) + 1
                              : static_cast<long>(std::ceil(t1 * rate - 1e-9));
  for (long k = k0; k < k1; ++k) {
    if (cancel && (k - k0) % kCancelPollSamples == 0 && cancel()) throw PlanCancelled();
    const double t = static_cast<double>(k) / rate;
    const Status st = evaluate(robot, data, motion.sample(t), s);
    MotionViolation v{t, data.chain, "", ""};
    const auto fail = [&] {
      v.segment = segment_of(motion, t);
      return v;
    };
    if (st != Status::Ok) {
      v.what = std::string(to_string(st));
      if (st == Status::OutOfTravel && data.chain >= 0)
        v.what += fmt::format(" (d = {:.4f} m, travel [{}, {}] m)", data.d[data.chain],
                              robot.chain[data.chain].d_min, robot.chain[data.chain].d_max);
      if (st == Status::Singular)
        v.what += fmt::format(" (min e·s = {:.3f}, limit {}; |det Jx| = {:.4f}, limit {})",
                              data.margins.min_transmission, robot.singular.min_transmission,
                              data.margins.det_Jx, robot.singular.min_det_Jx);
      return fail();
    }
    for (int i = 0; i < 3; ++i) {
      v.chain = i;
      if (std::abs(s.d_dot[i]) > limits.max_velocity) {
        v.what = fmt::format("slider speed {:.3f} m/s > limit {} m/s", std::abs(s.d_dot[i]), limits.max_velocity);
        return fail();
      }
      if (std::abs(s.d_ddot[i]) > limits.max_acceleration) {
        v.what = fmt::format("slider acceleration {:.2f} m/s² > limit {} m/s²", std::abs(s.d_ddot[i]),
                             limits.max_acceleration);
        return fail();
      }
      if (std::abs(s.tau[i]) > tau_max[i]) {
        v.what = fmt::format("motor torque {:.3f} N·m > limit {} N·m", std::abs(s.tau[i]), tau_max[i]);
        return fail();
      }
    }
  }
  return std::nullopt;
}

}  // namespace

ScalingLimits scaling_limits(const MotionLimits& limits, const Vec3& tau_max) noexcept {
  ScalingLimits s;
  s.torque = tau_max;
  s.slider_velocity = limits.max_velocity;
  s.slider_acceleration = limits.max_acceleration;
  return s;
}

std::optional<MotionViolation> check_motion(const Robot& robot, const Trajectory& motion, double rate,
                                            const MotionLimits& limits, const Vec3& tau_max,
                                            const PlanCancel& cancel) {
  return check_range(robot, motion, rate, limits, tau_max, 0.0, motion.duration(), cancel, true);
}

Motion plan_motion(const Robot& robot, const Vec3& start, std::shared_ptr<const Trajectory> path, double duration,
                   double rate, const MotionLimits& limits, const Vec3& tau_max, const PlanCancel& cancel) {
  if (!start.allFinite()) throw MotionError({0, -1, "start pose is not finite", "approach"});
  if (!path) throw std::invalid_argument("plan_motion: no path");
  if (duration < 0) duration = path->duration();
  Motion m;
  m.path = std::move(path);
  m.path_duration = duration;
  const TrajectoryPoint first = m.path->sample(0.0), last = m.path->sample(duration);
  // Enter the path from rest over 0.5 s (longer if the path starts fast), so
  // the approach itself is a plain rest-to-rest move. A path that starts at
  // rest is entered directly.
  const bool starts_at_rest = first.v.norm() + first.a.norm() < 1e-12;
  const double T_entry = starts_at_rest ? 0.0 : std::max(0.5, 2.0 * first.v.norm() / 0.5);
  m.entry = make_entry(first, T_entry);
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
    v = check_range(robot, m, rate, limits, tau_max, 0.0, m.t_entry(), cancel);
    if (!v) break;
    if (v->what.find("limit") == std::string::npos) break;  // not a matter of time: unreachable etc.
  }
  if (v) throw MotionError(*v);
  v = check_range(robot, m, rate, limits, tau_max, m.t_entry(), m.t_path(), cancel);
  if (v) throw MotionError(*v);
  v = check_range(robot, m, rate, limits, tau_max, m.t_path(), m.t_stop(), cancel);
  if (v) throw MotionError(*v);
  // The shortest stop that respects every limit (longer stops travel further);
  // none for a path that ends at rest.
  if (last.v.norm() + last.a.norm() < 1e-12) {
    m.stop = make_stop(last, 0.0);
    v = check_range(robot, m, rate, limits, tau_max, m.t_stop(), m.t_end(), cancel, true);
    if (v) throw MotionError(*v);
    return m;
  }
  for (double Ts = 0.1; Ts <= 2.0 + 1e-9; Ts += 0.05) {
    m.stop = make_stop(last, Ts);
    v = check_range(robot, m, rate, limits, tau_max, m.t_stop(), m.t_end(), cancel, true);
    if (!v) return m;
  }
  throw MotionError(*v);
}

}  // namespace lindelta
