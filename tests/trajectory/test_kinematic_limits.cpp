// The constant Cartesian limits of a planner without a dynamic model: any
// motion within them keeps every limit at every point of the workspace (the
// bound holds in random directions), and they are not needlessly low (at the
// worst point some direction comes close to a limit).
#include <gtest/gtest.h>

#include <random>

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/trajectory/kinematic_limits.hpp"

using namespace lindelta;

namespace {

double worst_ratio(const Robot& robot, const MotionLimits& lim, const Vec3& P, const Vec3& v, const Vec3& a) {
  Data data;
  if (inverse_dynamics(robot, data, P, v, a) != Status::Ok) return -1;
  double w = 0;
  for (int i = 0; i < 3; ++i)
    w = std::max({w, std::abs(data.tau[i]) / lim.max_torque[i], std::abs(data.d_dot[i]) / lim.max_velocity,
                  std::abs(data.d_ddot[i]) / lim.max_acceleration});
  return w;
}

TEST(WorkspaceEnvelope, AnyMotionWithinTheLimitsKeepsEveryLimitAndTheWorstPointIsTight) {
  Robot robot = reference_robot();
  robot.m_load = 0.1;
  const MotionLimits lim;
  const Vec3 lo(-0.2, -0.2, -1.05), hi(0.2, 0.2, -0.9);
  const WorkspaceEnvelope env(robot, lim, lo, hi, 0.05);
  ASSERT_GT(env.points(), 50);
  const double v = 0.5 * env.max_velocity(), a = env.max_acceleration(v);
  ASSERT_GT(a, 1.0);
  EXPECT_LT(env.max_acceleration(0.9 * env.max_velocity()), a);  // speed costs acceleration
  EXPECT_EQ(env.max_acceleration(1.01 * env.max_velocity()), 0.0);
  std::mt19937 rng(3);
  std::normal_distribution<double> n;
  const auto unit = [&] {
    const Vec3 d(n(rng), n(rng), n(rng));
    return Vec3(d / d.norm());
  };
  double worst = 0;
  for (double x = lo.x(); x <= hi.x() + 1e-9; x += 0.05)
    for (double y = lo.y(); y <= hi.y() + 1e-9; y += 0.05)
      for (double z = lo.z(); z <= hi.z() + 1e-9; z += 0.05)
        for (int k = 0; k < 20; ++k) {
          const double w = worst_ratio(robot, lim, Vec3(x, y, z), v * unit(), a * unit());
          if (w >= 0) worst = std::max(worst, w);
        }
  EXPECT_LE(worst, 1.0 + 1e-9);
  // At the worst point, the worst directions (searched at random) come near a limit.
  const Vec3 P = env.worst_point(v);
  double best = 0;
  for (int k = 0; k < 20000; ++k) best = std::max(best, worst_ratio(robot, lim, P, v * unit(), a * unit()));
  EXPECT_GT(best, 0.9);
}

}  // namespace
