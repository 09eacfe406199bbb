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

// Rest to rest on the given grid (from 0 to the path's length).
ToppraScaling toppra_scaling(const Robot& robot, const BlendedPath& path, const MotionLimits& limits,
                             const std::vector<double>& grid);

}  // namespace lindelta::test
