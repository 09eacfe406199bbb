// What a planner without a dynamic model has: constant Cartesian limits,
// |Ṗ| ≤ v and |P̈| ≤ a, chosen once so that any motion within them keeps
// every motor torque, slider speed and slider acceleration within its limit
// everywhere in the workspace. With ḋ = J Ṗ, d̈ = J P̈ + u(Ṗ) and
// τ = M J P̈ + h(Ṗ) + G (u and h quadratic in Ṗ), at every point and for
// each axis i:
//   v ‖J_i‖ ≤ v_slider,   a ‖J_i‖ + v² ρ(U_i) ≤ a_slider,
//   a ‖(M J)_i‖ + v² ρ(H_i) ≤ τ_max,i − |G_i|,
// with ρ the largest |eigenvalue| of the quadratic form's matrix (its worst
// direction). Every pair (v, a_max(v)) is such a set of limits; the figure
// compares the one that gives the shortest cycle. Offline (allocates).
#pragma once
#include <vector>

#include "lindelta/model/robot.hpp"
#include "lindelta/trajectory/time_optimal.hpp"

namespace lindelta {

class WorkspaceEnvelope {
 public:
  // Over the grid lo..hi with spacing `step` [m]: every point the robot
  // reaches within travel and singularity margins.
  WorkspaceEnvelope(const Robot& robot, const MotionLimits& limits, const Vec3& lo, const Vec3& hi, double step);
  int points() const noexcept { return points_; }
  double max_velocity() const noexcept { return v_max_; }  // beyond it no acceleration is left
  double max_acceleration(double v) const noexcept;       // a_max(v), 0 if none
  Vec3 worst_point(double v) const noexcept;               // where a_max(v) is set

 private:
  struct Bound {  // a·alpha + v²·beta ≤ gamma
    float alpha, beta, gamma;
    int point;
  };
  std::vector<Bound> bounds_;
  std::vector<Vec3> where_;
  double v_max_ = 0;
  int points_ = 0;
};

}  // namespace lindelta
