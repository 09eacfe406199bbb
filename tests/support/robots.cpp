#include "support/robots.hpp"

namespace lindelta::test {

Robot perturbed_robot() {
  Robot robot = reference_robot();
  robot.name = "perturbed";
  // Fixed tables rather than random draws: the same robot on every platform.
  const Vec3 df0[3] = {{0.8, -0.3, 0.5}, {-0.6, 0.9, -0.2}, {0.1, -0.7, -0.9}};
  const Vec3 ds[3] = {{-0.5, 0.7, 0.2}, {0.9, -0.1, -0.6}, {-0.2, -0.8, 0.4}};
  const Vec3 db[3] = {{0.6, 0.2, -0.4}, {-0.9, 0.5, 0.3}, {0.3, -0.8, 0.7}};
  const double kl[3] = {1.015, 0.985, 1.007}, kms[3] = {1.2, 0.85, 1.05}, kml[3] = {0.8, 1.15, 1.02};
  const double kr[3] = {1.1, 0.9, 1.03}, kJ[3] = {1.3, 0.75, 1.1};
  const double dmin[3] = {-0.01, -0.02, -0.005}, dmax[3] = {0.015, 0.02, 0.01};
  for (int i = 0; i < 3; ++i) {
    Chain& ch = robot.chain[i];
    ch.f0 += 0.01 * df0[i];
    ch.s = (ch.s + 0.04 * ds[i]).normalized();
    ch.b += 0.005 * db[i];
    ch.l *= kl[i];
    ch.m_s *= kms[i];
    ch.m_l *= kml[i];
    ch.d_min += dmin[i];
    ch.d_max += dmax[i];
    robot.drive[i].r *= kr[i];
    robot.drive[i].J_m *= kJ[i];
  }
  robot.m_p *= 1.2;
  robot.m_load = 0.1;
  return robot;
}

}  // namespace lindelta::test
