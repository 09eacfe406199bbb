// The jerk-limited scaling: continuous acceleration, jerk within its bound
// (finite differences of the Ruckig phases), every limit kept along the path.
#include <gtest/gtest.h>

#include <algorithm>

#include "lindelta/trajectory/jerk_limited.hpp"
#include "lindelta/trajectory/time_scaled_path.hpp"
#include "lindelta/trajectory/torque_sample.hpp"
#include "paths.hpp"

using namespace lindelta;

namespace {

TEST(JerkLimitedProfile, IsRuckigsRestToRestProfileWithItsLimits) {
  const PathLimits lim{1.2, 15.0, 800.0};
  const SpeedProfile p = jerk_limited_profile(0.3, lim);
  EXPECT_NEAR(p.length(), 0.3, 1e-12);
  double vmax = 0, amax = 0, jmax = 0;
  const double h = 1e-6;
  for (double t = h; t < p.duration() - h; t += 1e-4) {
    const PathState a = p.at(t - h), b = p.at(t + h), c = p.at(t);
    EXPECT_NEAR((b.s - a.s) / (2 * h), c.v, 1e-6);
    EXPECT_NEAR((b.v - a.v) / (2 * h), c.a, 1e-5);
    EXPECT_LT(std::abs(b.a - a.a), 2 * h * lim.jerk * 1.0001);  // no jump in s̈
    vmax = std::max(vmax, c.v);
    amax = std::max(amax, std::abs(c.a));
    jmax = std::max(jmax, std::abs(c.j));
  }
  EXPECT_LT(vmax, lim.velocity * (1 + 1e-9));
  EXPECT_GT(vmax, lim.velocity * 0.999);  // long enough to cruise
  EXPECT_LT(amax, lim.acceleration * (1 + 1e-9));
  EXPECT_NEAR(jmax, lim.jerk, 1e-9 * lim.jerk);
  // Time-optimal for these limits: jerk ramps of a/j, cruise, symmetric.
  const double ta = lim.velocity / lim.acceleration + lim.acceleration / lim.jerk;
  EXPECT_NEAR(p.duration(), 0.3 / lim.velocity + ta, 1e-6);
}

TEST(JerkLimited, KeepsEveryLimitWithContinuousAccelerationAndIsSlowerThanTimeOptimal) {
  Robot robot = reference_robot();
  robot.m_load = 0.1;
  const auto path = test::standard_half();
  const ScalingLimits lim;
  const ScalingProblem pb = torque_problem(robot, *path, lim, default_grid(*path));
  const SpeedProfile fastest = solve_time_optimal(pb);
  const double jerk = 2000;
  const JerkLimitedChoice jl = choose_jerk_limited(pb, *path, jerk, 80.0, 0.995);
  const TimeScaledPath tr(path, jl.profile, 0.1);
  EXPECT_GT(tr.duration(), fastest.duration());
  EXPECT_LT(tr.duration(), 1.5 * fastest.duration());
  EXPECT_EQ(jl.limits.size(), path->breaks().size());
  Data data;
  TorqueSample s;
  const double h = 1e-6;
  double worst = 0;
  for (double t = 2 * h; t < tr.duration() - 2 * h; t += 2.5e-4) {
    const PathState a = jl.profile.at(t - h), b = jl.profile.at(t + h);
    EXPECT_LT(std::abs(b.a - a.a), 2 * h * jerk * 1.001) << "jump in s̈ at t = " << t;
    EXPECT_GE(b.v, 0.0);
    ASSERT_EQ(evaluate(robot, data, tr.sample(t), s), Status::Ok);
    for (int i = 0; i < 3; ++i)
      worst = std::max({worst, std::abs(s.tau[i]) / lim.torque[i], std::abs(s.d_dot[i]) / lim.slider_velocity,
                        std::abs(s.d_ddot[i]) / lim.slider_acceleration});
    // Position, velocity, acceleration of P by finite differences (away from
    // the knots, where the jerk jumps).
    const auto it = std::lower_bound(jl.profile.t.begin(), jl.profile.t.end(), t - h);
    if (it != jl.profile.t.end() && *it <= t + h) continue;
    const TrajectoryPoint pa = tr.sample(t - h), pb2 = tr.sample(t + h), pc = tr.sample(t);
    EXPECT_LT(((pb2.p - pa.p) / (2 * h) - pc.v).norm(), 1e-6 * (1 + pc.v.norm()));
    EXPECT_LT(((pb2.v - pa.v) / (2 * h) - pc.a).norm(), 1e-4 * (1 + pc.a.norm()));
  }
  EXPECT_LT(worst, 1.0);
  EXPECT_GT(worst, 0.95);  // the limits are used, not left idle
}

}  // namespace
