// The model alone: inverse kinematics and dynamics of the reference robot.
#include <cstdio>

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"

int main() {
  using namespace lindelta;
  const Robot robot = reference_robot();
  Data data;
  if (inverse_dynamics(robot, data, Vec3(0.05, 0, -0.9), Vec3(0.1, 0, 0), Vec3(0, 1, 0)) != Status::Ok) return 1;
  std::printf("model only: tau = %.6f %.6f %.6f\n", data.tau[0], data.tau[1], data.tau[2]);
  return data.tau.allFinite() && data.tau.norm() > 0 ? 0 : 1;
}
