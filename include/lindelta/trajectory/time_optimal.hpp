// Time-optimal scaling of a path under the motors' torque limits (docs/motion.md).
//
// Along P(s) every motor torque is linear in (s̈, ṡ²):
//   τ = M(d)(d' s̈ + d'' ṡ²) + c(d, d') ṡ² + G(d) = a(s) s̈ + b(s) ṡ² + g(s),
// and so are the slider accelerations (d̈ = d' s̈ + d'' ṡ²), while the slider
// speeds bound ṡ² alone. On a grid s_0 … s_N with s̈ = u_k constant on each
// interval (ṡ²_{k+1} = ṡ²_k + 2 Δ_k u_k), each grid point's constraints are
// half-planes in (u, x = ṡ²). Eliminating u pairwise (Fourier–Motzkin, no LP
// solver) gives each point's admissible x as an interval in closed form: a
// backward pass builds the sets from which rest at the end is reachable, a
// forward pass takes the largest u that stays in them (TOPP-RA's scheme).
// Set-up path (allocates, throws).
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

#include "lindelta/model/robot.hpp"
#include "lindelta/trajectory/limits.hpp"
#include "lindelta/trajectory/path.hpp"
#include "lindelta/trajectory/speed_profile.hpp"
#include "lindelta/error.hpp"

namespace lindelta {

// lo ≤ α s̈ + β ṡ² + γ ≤ hi at one grid point.
struct ScalingRow {
  double alpha = 0, beta = 0, gamma = 0, lo = 0, hi = 0;
};

// The discretised problem: rows_per_point rows at each of the N + 1 grid
// points s[k] (row r of point k at rows[k * rows_per_point + r]) and an upper
// bound on ṡ² there (speed limits).
struct ScalingProblem {
  std::vector<double> s;
  int rows_per_point = 0;
  std::vector<ScalingRow> rows;
  std::vector<double> x_max;
};

// A point of the path the robot cannot take (status from the model).
class PathError : public Error {
 public:
  PathError(double s, const Vec3& p, Status st, int chain, const std::string& what)
      : Error(ErrorKind::Motion, what), s(s), point(p), status(st), chain(chain) {}
  double s;
  Vec3 point;
  Status status;
  int chain;  // 0..2 or -1
};

// No time scaling exists (a limit is exceeded even at rest, e.g. gravity
// alone needs more torque than allowed): names the path parameter and the row.
class InfeasibleError : public Error {
 public:
  InfeasibleError(double s, int row, const std::string& what) : Error(ErrorKind::Motion, what), s(s), row(row) {}
  double s;
  int row;  // the row of the problem at fault, -1 if unknown
};

// The grid a path is scaled on by default: 2 mm along the lines, 0.25 mm in
// the blends (where P'' and with it the constraints change fastest), at least
// 8 intervals per piece.
std::vector<double> default_grid(const BlendedPath& path);
// A uniform grid of n intervals over [0, length].
std::vector<double> uniform_grid(double length, int n);

// At the grid points s (from 0 to length): torque rows (motor i = row i),
// slider acceleration rows (3 + i) and the slider-speed bound on ṡ².
// Friction is covered conservatively: each torque limit is lowered by the
// largest friction torque the slider-speed limit allows. Throws PathError.
ScalingProblem torque_problem(const Robot& robot, const BlendedPath& path, const MotionLimits& limits,
                              const std::vector<double>& grid);

// Constant Cartesian limits instead (what a planner without a dynamic model
// has): |Ṗ| ≤ v_max and |P̈| ≤ a_max (the disc of P̈ in the plane of P', P''
// approximated from inside by 16 sides).
ScalingProblem cartesian_problem(const BlendedPath& path, double v_max, double a_max, const std::vector<double>& grid);

// The maximum velocity curve (TOPP-RA's "MVC"): at each grid point the
// largest ṡ for which some s̈ keeps every limit there.
std::vector<double> max_speed_curve(const ScalingProblem& problem);

// The time-optimal rest-to-rest scaling of the problem (knots at the grid
// points, s̈ constant between them). Throws InfeasibleError.
SpeedProfile solve_time_optimal(const ScalingProblem& problem);

}  // namespace lindelta
