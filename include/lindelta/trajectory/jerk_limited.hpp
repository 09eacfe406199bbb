// Jerk-limited time scaling of a path with Ruckig (Community version), for
// belts that must not ring: s̈ continuous, |s⃛| ≤ j. Each straight piece is a
// Ruckig state-to-state segment (seven phases of constant jerk) from the speed
// it enters with to the speed it leaves with, within its own path speed and
// acceleration limits (v, a); each corner blend is passed at constant speed
// (s̈ = 0: its zero end curvature makes the centripetal acceleration rise and
// fall continuously). The limits are chosen from the model: per piece the
// fastest (v, a) whose profile keeps every torque, slider speed and slider
// acceleration within its limit (checked on the problem's rows; the move
// planner then checks the exact model at every sample), the corner speeds a
// common fraction of each corner's largest constant speed, that fraction the
// one giving the shortest move. Set-up path (allocates, throws).
#pragma once
#include <vector>

#include "lindelta/trajectory/path.hpp"
#include "lindelta/trajectory/speed_profile.hpp"
#include "lindelta/trajectory/time_optimal.hpp"

namespace lindelta {

// Along the path: speed [m/s], acceleration [m/s²], jerk [m/s³].
struct PathLimits {
  double velocity = 0, acceleration = 0, jerk = 0;
};

// Ruckig's minimum-time profile over `length` from speed v0 to v1 (s̈ = 0 at
// both ends) within `limits`. Throws std::runtime_error naming Ruckig's result
// if it finds none.
SpeedProfile jerk_limited_profile(double length, const PathLimits& limits, double v0 = 0, double v1 = 0);

// The largest |row| / bound (and ṡ / its bound) along `profile`, sampled every
// dt, with the problem's rows interpolated linearly between its grid points:
// ≤ 1 means within every limit.
double worst_ratio(const ScalingProblem& problem, const SpeedProfile& profile, double dt);

struct JerkLimitedChoice {
  SpeedProfile profile;         // the whole path, rest to rest
  std::vector<PathLimits> limits;  // per piece of the path: (v, a, j) of a line, (v, 0, 0) of a blend
  int evaluations = 0;          // Ruckig profiles computed in the search
};

// The jerk-limited profile of `path` (whose problem is `problem`) with jerk
// `jerk`, keeping worst_ratio ≤ ceiling; accelerations are searched up to
// a_max (e.g. the time-optimal profile's peak). Throws InfeasibleError if no
// profile keeps the limits.
JerkLimitedChoice choose_jerk_limited(const ScalingProblem& problem, const BlendedPath& path, double jerk,
                                      double a_max, double ceiling = 1.0);

}  // namespace lindelta
