// The same time-optimal scaling by TOPP-RA (its C++ library, Seidel LP solver,
// interpolation discretisation): the path in slider coordinates d(s) = IK(P(s)),
// its JointTorque constraint fed by lindelta's Cartesian inverse dynamics
// (d, ḋ, d̈ → FK, P, Ṗ, P̈ → τ), LinearJointVelocity and LinearJointAcceleration
// for the slider limits. Nothing of TOPP-RA shows in this header.
#pragma once
#include <string>
#include <vector>

#include "lindelta/model/robot.hpp"
#include "lindelta/trajectory/path.hpp"
#include "lindelta/trajectory/time_optimal.hpp"

namespace lindelta::test {

struct ToppraScaling {
  bool ok = false;
  std::string error;
  std::vector<double> s, x;  // grid and ṡ² at each point
  double duration = 0;       // Σ 2Δ / (√x_k + √x_{k+1})
};

// Rest to rest on the given grid (from 0 to the path's length), TOPP-RA as
// its users call it: the path and the torque through its own interfaces
// (JointTorque's computeInverseDynamics per grid point, interpolation
// discretisation). Most of its time is this adapter's model code.
ToppraScaling toppra_scaling(const Robot& robot, const BlendedPath& path, const MotionLimits& limits,
                             const std::vector<double>& grid);

// TOPP-RA's solver alone on constraint data lindelta already computed: the
// rows of `problem` (torque_problem(), the same a, b, c per grid point and
// ṡ² bounds lindelta's solve_time_optimal() takes) handed to TOPP-RA as one
// linear constraint, interpolation discretisation (as toppra_scaling and as
// lindelta's own passes), Seidel's LP solver. Prepare once, solve many times.
// `problem` must outlive the solver (its rows are read at each solve).
class ToppraSolver {
 public:
  explicit ToppraSolver(const ScalingProblem& problem);
  ~ToppraSolver();
  ToppraSolver(const ToppraSolver&) = delete;
  ToppraSolver& operator=(const ToppraSolver&) = delete;
  ToppraScaling solve();  // TOPPRA::computePathParametrization(0, 0)

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace lindelta::test
