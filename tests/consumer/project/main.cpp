// Computes one torque and one jerk-limited profile with lindelta: proves
// headers, libraries and transitive dependencies (Ruckig, linked by lindelta's
// trajectory layer) come with `lindelta::lindelta` (installed) and with the
// single layer `lindelta::trajectory` (as a subdirectory).
#include <cstdio>

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/trajectory/jerk_limited.hpp"
#include "lindelta/trajectory/paper_trajectory.hpp"

int main() {
  using namespace lindelta;
  const Robot robot = reference_robot();
  Data data;
  const TrajectoryPoint p = sample(*paper_trajectory("spiral"), 0.5);
  if (inverse_dynamics(robot, data, p.p, p.v, p.a) != Status::Ok) return 1;
  std::printf("tau = %.6f %.6f %.6f\n", data.tau[0], data.tau[1], data.tau[2]);
  const SpeedProfile jl = jerk_limited_profile(0.3, {1.0, 10.0, 500.0});
  std::printf("jerk-limited 0.3 m: %.4f s\n", jl.duration());
  return data.tau.allFinite() && jl.duration() > 0.3 ? 0 : 1;
}
