// Computes one torque with the installed library: proves headers, libraries
// and transitive dependencies come with `lindelta::lindelta`.
#include <cstdio>

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/trajectory/paper_trajectory.hpp"

int main() {
  using namespace lindelta;
  const Robot robot = reference_robot();
  Data data;
  const TrajectoryPoint p = sample(*paper_trajectory("spiral"), 0.5);
  if (inverse_dynamics(robot, data, p.p, p.v, p.a) != Status::Ok) return 1;
  std::printf("tau = %.6f %.6f %.6f\n", data.tau[0], data.tau[1], data.tau[2]);
  return data.tau.allFinite() ? 0 : 1;
}
