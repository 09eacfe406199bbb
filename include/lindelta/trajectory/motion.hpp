// The motion actually commanded in a run: a rest-to-rest move from where the
// robot is to a point just before the path, an entry ramp from rest there to
// the path's start state (P, Ṗ, P̈ at its t = 0), the path, and a smooth stop.
// Segments join with continuous position, velocity and acceleration.
#pragma once
#include <array>

#include "lindelta/trajectory/paper_trajectory.hpp"

namespace lindelta {

// Per-axis quintic from one (p, v, a) state to another over [0, T].
struct Quintic {
  std::array<Vec3, 6> c{};  // p(τ) = Σ c_k τ^k
  double T = 0;
};
Quintic make_quintic(const TrajectoryPoint& from, const TrajectoryPoint& to, double T) noexcept;
TrajectoryPoint sample(const Quintic& q, double t) noexcept;  // t clamped to [0, T]

struct Motion {
  Quintic approach;  // rest at the start pose → rest at the entry point
  Quintic entry;     // rest at the entry point → the path's state at its t = 0
  SpiralPath path;
  double path_duration = 0;
  Quintic stop;      // the path's state at its end → rest
  double t_entry() const noexcept { return approach.T; }
  double t_path() const noexcept { return approach.T + entry.T; }
  double t_stop() const noexcept { return t_path() + path_duration; }
  double t_end() const noexcept { return t_stop() + stop.T; }
};

// Samples the whole motion; t from 0 (start of the approach) to t_end().
// The returned point's t is the motion time.
TrajectoryPoint sample(const Motion& m, double t) noexcept;

// An entry ramp of duration T from rest to `start`, beginning where a ramp of
// constant jerk would (p − v T/2 + a T²/12): no backing up, no overshoot.
Quintic make_entry(const TrajectoryPoint& start, double T) noexcept;

// A stop that comes to rest from `end` in T seconds, ending where a uniform
// deceleration would (p + v T/2): the natural, shortest-excursion choice.
Quintic make_stop(const TrajectoryPoint& end, double T) noexcept;

}  // namespace lindelta
