#include "lindelta/trajectory/motion.hpp"

#include <algorithm>

namespace lindelta {

Quintic make_quintic(const TrajectoryPoint& from, const TrajectoryPoint& to, double T) noexcept {
  // Boundary conditions p, v, a at 0 and T; closed form of the 6×6 solve.
  Quintic q;
  if (!(T > 0)) {  // nothing to ramp: hold `to`
    for (Vec3& c : q.c) c.setZero();
    q.c[0] = to.p;
    return q;
  }
  q.T = T;
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  const Vec3 dp = to.p - from.p;
  q.c[0] = from.p;
  q.c[1] = from.v;
  q.c[2] = 0.5 * from.a;
  q.c[3] = (20 * dp - (8 * to.v + 12 * from.v) * T - (3 * from.a - to.a) * T2) / (2 * T3);
  q.c[4] = (-30 * dp + (14 * to.v + 16 * from.v) * T + (3 * from.a - 2 * to.a) * T2) / (2 * T4);
  q.c[5] = (12 * dp - 6 * (to.v + from.v) * T + (to.a - from.a) * T2) / (2 * T5);
  return q;
}

TrajectoryPoint sample(const Quintic& q, double t) noexcept {
  const double s = std::clamp(t, 0.0, q.T);
  TrajectoryPoint pt;
  pt.t = t;
  const auto& c = q.c;
  pt.p = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))));
  pt.v = c[1] + s * (2 * c[2] + s * (3 * c[3] + s * (4 * c[4] + s * 5 * c[5])));
  pt.a = 2 * c[2] + s * (6 * c[3] + s * (12 * c[4] + s * 20 * c[5]));
  return pt;
}

Quintic make_stop(const TrajectoryPoint& end, double T) noexcept {
  TrajectoryPoint rest;
  rest.p = end.p + 0.5 * T * end.v;
  return make_quintic(end, rest, T);
}

Quintic make_entry(const TrajectoryPoint& start, double T) noexcept {
  TrajectoryPoint rest;
  rest.p = start.p - 0.5 * T * start.v + (T * T / 12.0) * start.a;
  return make_quintic(rest, start, T);
}

TrajectoryPoint Motion::sample(double t) const noexcept {
  TrajectoryPoint pt;
  if (t < t_entry()) {
    pt = lindelta::sample(approach, t);
  } else if (t < t_path()) {
    pt = lindelta::sample(entry, t - t_entry());
  } else if (t < t_stop() && path) {
    pt = path->sample(t - t_path());
  } else {
    pt = lindelta::sample(stop, t - t_stop());
  }
  pt.t = t;
  return pt;
}

TrajectoryPoint sample(const Motion& m, double t) noexcept { return m.sample(t); }

std::optional<double> Motion::payload() const noexcept { return path ? path->payload() : std::nullopt; }

std::string_view Motion::name() const noexcept { return path ? path->name() : std::string_view("motion"); }

int Motion::part_at(double t) const noexcept {
  if (!path || t < t_path() || t > t_stop()) return -1;
  return path->part_at(t - t_path());
}

Repetition Motion::repetition() const noexcept {
  Repetition r = path ? path->repetition() : Repetition{};
  if (r.count < 1 || r.first + r.count * r.period > path_duration + 1e-9) return {};  // cut short: no longer whole
  r.first += t_path();
  return r;
}

long Motion::repetition_at(double t) const noexcept {
  if (!path || t < t_path() || t > t_stop()) return -1;
  return path->repetition_at(t - t_path());
}

std::string Motion::part(double t) const {
  if (t < t_entry()) return "approach";
  if (t < t_path()) return "entry";
  if (t < t_stop() || !(stop.T > 0)) {
    const std::string inner = path ? path->part(std::min(t - t_path(), path_duration)) : std::string();
    return inner.empty() ? "path" : "path: " + inner;
  }
  return "stop";
}

}  // namespace lindelta
