// Jerk-limited time scaling of a path with Ruckig (Community version), for
// belts that must not ring: s̈ continuous and the jerk of the platform and of
// every slider within the limit j. Along P(s) the jerks are
//   P⃛ = P' s⃛ + 3 P'' ṡ s̈ + P''' ṡ³,   d⃛ = d' s⃛ + 3 d'' ṡ s̈ + d''' ṡ³,
// so on a line (P'' = P''' = 0) the platform's jerk is s⃛ itself while a
// slider's is not (d', d'', d''' of the inverse kinematics), and in a corner
// blend passed at constant speed v both are P''' v³ and d''' v³.
// Each straight piece is a Ruckig state-to-state segment (seven phases of
// constant jerk) from the speed it enters with to the speed it leaves with,
// within its own path speed, acceleration and jerk (v, a, j_path ≤ j); each
// corner blend is passed at constant speed (s̈ = 0). The limits are chosen
// from the model: per piece the fastest (v, a) whose profile keeps every
// torque, slider speed, slider acceleration and jerk within its limit
// (checked on the problem's rows and jerk terms; the move planner then
// checks the exact model at every sample), the corner speeds a common
// fraction of each corner's largest constant speed, that fraction the one
// giving the shortest move. Set-up path (allocates, throws).
#pragma once
#include <array>
#include <vector>

#include "lindelta/model/robot.hpp"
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

// At the grid points of a scaling problem: the jerk of the platform and of
// each slider as A s⃛ + B ṡ s̈ + C ṡ³, i.e. (A, B, C) = (P', 3 P'', P''') and,
// component i for slider i, (d', 3 d'', d''') — d''' by differences of d''
// along s within each piece. Throws PathError where the model cannot take a point.
struct JerkTerms {
  std::vector<std::array<Vec3, 3>> platform, slider;  // per grid point: A, B, C
};
JerkTerms jerk_terms(const Robot& robot, const BlendedPath& path, const std::vector<double>& grid);

struct JerkLimitedChoice {
  SpeedProfile profile;            // the whole path, rest to rest
  std::vector<PathLimits> limits;  // per piece of the path: (v, a, j_path) of a line, (v, 0, 0) of a blend
  int evaluations = 0;             // Ruckig profiles computed in the search
};

// The jerk-limited profile of `path` (whose problem is `problem` and jerk
// terms `terms`, on the same grid) with jerk at most `jerk` for the platform
// and every slider, keeping every row and jerk within `ceiling` of its bound;
// accelerations are searched up to a_max (e.g. the time-optimal profile's
// peak). Throws InfeasibleError if no profile keeps the limits.
JerkLimitedChoice choose_jerk_limited(const ScalingProblem& problem, const JerkTerms& terms, const BlendedPath& path,
                                      double jerk, double a_max, double ceiling = 1.0);

}  // namespace lindelta
