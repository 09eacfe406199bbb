#include "lindelta/trajectory/motion_summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "lindelta/io/line_writer.hpp"
#include "lindelta/trajectory/torque_sample.hpp"

namespace lindelta {

MotionSummary summarize_motion(const Robot& robot, const Trajectory& motion, const MotionLimits& lim, double rate) {
  if (!(rate > 0)) throw std::invalid_argument("summarize_motion: rate must be > 0");
  MotionSummary s;
  s.duration = motion.duration();
  Data data;
  TorqueSample smp;
  const long n = static_cast<long>(std::floor(s.duration * rate + 1e-9));
  long torque = 0, speed = 0, accel = 0, none = 0;
  for (long k = 0; k <= n; ++k) {
    const double t = k / rate;
    const Status st = evaluate(robot, data, motion.sample(t), smp);
    if (st != Status::Ok) throw std::runtime_error(fmt::format("t = {:.4f} s: {}", t, to_string(st)));
    double rt = 0, rv = 0, ra = 0;
    for (int i = 0; i < 3; ++i) {
      s.peak_tau[i] = std::max(s.peak_tau[i], std::abs(smp.tau[i]));
      s.peak_speed = std::max(s.peak_speed, std::abs(smp.d_dot[i]));
      s.peak_acceleration = std::max(s.peak_acceleration, std::abs(smp.d_ddot[i]));
      rt = std::max(rt, std::abs(smp.tau[i]) / lim.max_torque[i]);
      rv = std::max(rv, std::abs(smp.d_dot[i]) / lim.max_velocity);
      ra = std::max(ra, std::abs(smp.d_ddot[i]) / lim.max_acceleration);
    }
    const double top = std::max({rt, rv, ra});
    if (top < 0.99) ++none;
    else if (top == rt) ++torque;
    else if (top == rv) ++speed;
    else ++accel;
  }
  const double total = static_cast<double>(n + 1);
  s.share_torque = torque / total;
  s.share_speed = speed / total;
  s.share_acceleration = accel / total;
  s.share_none = none / total;
  return s;
}

std::string format_motion_summary(const MotionSummary& s, const MotionLimits& lim, int cycles) {
  std::string text = fmt::format("duration {:.4f} s", s.duration);
  if (cycles > 0)
    text += fmt::format(" = {} cycle{} of {:.4f} s: {:.1f} cycles/min", cycles, cycles > 1 ? "s" : "",
                        s.duration / cycles, 60.0 * cycles / s.duration);
  text += "\nmotor  peak|tau| [N·m]  limit [N·m]   use\n";
  for (int i = 0; i < 3; ++i)
    text += fmt::format("{:>5}  {:>14.4f}  {:>11.4g}  {:>5.1f}%\n", i + 1, s.peak_tau[i], lim.max_torque[i],
                        100 * s.peak_tau[i] / lim.max_torque[i]);
  text += fmt::format("slider speed peak {:.4f} m/s of {:.4g} ({:.1f}%), acceleration peak {:.3f} m/s² of {:.4g} ({:.1f}%)\n",
                      s.peak_speed, lim.max_velocity, 100 * s.peak_speed / lim.max_velocity,
                      s.peak_acceleration, lim.max_acceleration, 100 * s.peak_acceleration / lim.max_acceleration);
  text += fmt::format("governing limit (within 1 % of it), share of the time: torque {:.1f}%, slider speed {:.1f}%, "
                      "slider acceleration {:.1f}%, none {:.1f}%\n",
                      100 * s.share_torque, 100 * s.share_speed, 100 * s.share_acceleration, 100 * s.share_none);
  return text;
}

void write_scaling_csv(const std::string& file, const Robot& robot, const MovePlan& plan, const MotionLimits& lim) {
  std::string out = "segment,s,t,sd,sd_max,sd_speed_limit\n";
  int seg_no = 0;
  for (const MovePlan::Segment& seg : plan.segments()) {
    ++seg_no;
    const BlendedPath& path = seg.motion->path();
    const SpeedProfile& prof = seg.motion->profile();
    const ScalingProblem pb = torque_problem(robot, path, lim, default_grid(path));
    const std::vector<double> mvc = max_speed_curve(pb);
    for (std::size_t k = 0; k < pb.s.size(); ++k) {
      // The time at which the profile reaches s_k (s(t) never decreases).
      double lo = 0, hi = prof.duration();
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (prof.at(mid).s < pb.s[k]) lo = mid; else hi = mid;
      }
      const double t = k == 0 ? 0.0 : hi;
      const double sd = k == 0 || k + 1 == pb.s.size() ? 0.0 : prof.at(t).v;
      out += fmt::format("{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", seg_no, pb.s[k], seg.t0 + t, sd, mvc[k],
                         std::isfinite(pb.x_max[k]) ? std::sqrt(pb.x_max[k]) : 0.0);
    }
  }
  io::write_file(file, out);
}

}  // namespace lindelta
