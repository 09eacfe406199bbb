// The motion actually commanded in a run: a rest-to-rest move from where the
// robot is to a point just before the path, an entry ramp from rest there to
// the path's start state (P, Ṗ, P̈ at its t = 0), the path (any Trajectory),
// and a smooth stop. Segments join with continuous position, velocity and
// acceleration. A path that starts at rest needs no entry ramp and one that
// starts where the robot is needs no approach (a move list planned from the
// measured pose): those parts then last 0 s, as does the stop of a path that
// ends at rest, and the motion is the path itself.
#pragma once
#include <array>
#include <memory>

#include "lindelta/model/types.hpp"
#include "lindelta/trajectory/trajectory.hpp"

namespace lindelta {

// Per-axis quintic from one (p, v, a) state to another over [0, T]; T = 0 is
// the state `to` held.
struct Quintic {
  std::array<Vec3, 6> c{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};  // p(τ) = Σ c_k τ^k
  double T = 0;
};
Quintic make_quintic(const TrajectoryPoint& from, const TrajectoryPoint& to, double T) noexcept;
TrajectoryPoint sample(const Quintic& q, double t) noexcept;  // t clamped to [0, T]

struct Motion final : Trajectory {
  Quintic approach;  // rest at the start pose → rest at the entry point
  Quintic entry;     // rest at the entry point → the path's state at its t = 0
  std::shared_ptr<const Trajectory> path;
  double path_duration = 0;
  Quintic stop;      // the path's state at its end → rest
  double t_entry() const noexcept { return approach.T; }
  double t_path() const noexcept { return approach.T + entry.T; }
  double t_stop() const noexcept { return t_path() + path_duration; }
  double t_end() const noexcept { return t_stop() + stop.T; }

  // Motion time t from 0 (start of the approach) to t_end(); pt.t = t.
  double duration() const noexcept override { return t_end(); }
  TrajectoryPoint sample(double t) const noexcept override;
  std::optional<double> payload() const noexcept override;
  std::string_view name() const noexcept override;
  // "approach", "entry", "stop", or "path" followed by the path's own part.
  std::string part(double t) const override;
  // The path's parts, at the path's times.
  int parts() const noexcept override { return path ? path->parts() : 0; }
  int part_at(double t) const noexcept override;
  std::string part_name(int index) const override { return path ? path->part_name(index) : std::string(); }
  // The path's repetition, at motion times.
  Repetition repetition() const noexcept override;
  long repetition_at(double t) const noexcept override;
};

// The same as m.sample(t).
TrajectoryPoint sample(const Motion& m, double t) noexcept;

// An entry ramp of duration T from rest to `start`, beginning where a ramp of
// constant jerk would (p − v T/2 + a T²/12): no backing up, no overshoot.
Quintic make_entry(const TrajectoryPoint& start, double T) noexcept;

// A stop that comes to rest from `end` in T seconds, ending where a uniform
// deceleration would (p + v T/2): the natural, shortest-excursion choice.
Quintic make_stop(const TrajectoryPoint& end, double T) noexcept;

}  // namespace lindelta
