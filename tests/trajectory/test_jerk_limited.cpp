// The jerk-limited scaling: continuous acceleration, jerk within its bound
// (finite differences of the Ruckig phases), every limit kept along the path.
#include <gtest/gtest.h>

#include <algorithm>

#include "lindelta/model/kinematics.hpp"
#include "lindelta/trajectory/jerk_limited.hpp"
#include "lindelta/trajectory/moves.hpp"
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
  const MotionLimits lim;
  const ScalingProblem pb = torque_problem(robot, *path, lim, default_grid(*path));
  const SpeedProfile fastest = solve_time_optimal(pb);
  const double jerk = 2000;
  const JerkLimitedChoice jl =
      choose_jerk_limited(pb, jerk_terms(robot, *path, default_grid(*path)), *path, jerk, 80.0, 0.995);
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
      worst = std::max({worst, std::abs(s.tau[i]) / lim.max_torque[i], std::abs(s.d_dot[i]) / lim.max_velocity,
                        std::abs(s.d_ddot[i]) / lim.max_acceleration});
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

namespace {

// The jerk of what is commanded, from the samples alone: third differences
// of the platform's sampled positions and of each slider's position (the
// inverse kinematics of those positions), every 1 / rate from `phase` —
// nothing of the planner's own bookkeeping.
struct SampledJerk {
  double platform = 0, slider = 0;  // max |jerk| [m/s³]
  double platform_p99 = 0, slider_p99 = 0;
};

SampledJerk sampled_jerk(const Robot& robot, const Trajectory& tr, double phase, double rate) {
  std::vector<Vec3> p, d;
  Data data;
  for (double t = phase; t <= tr.duration() + 1 / rate; t += 1 / rate) {
    p.push_back(tr.sample(t).p);
    EXPECT_EQ(kinematics(robot, data, p.back(), Vec3::Zero(), Vec3::Zero()), Status::Ok);
    d.push_back(data.d);
  }
  std::vector<double> jp, js;
  const double r3 = rate * rate * rate;
  for (std::size_t k = 1; k + 2 < p.size(); ++k) {
    jp.push_back((p[k + 2] - 3 * p[k + 1] + 3 * p[k] - p[k - 1]).norm() * r3);
    js.push_back((d[k + 2] - 3 * d[k + 1] + 3 * d[k] - d[k - 1]).cwiseAbs().maxCoeff() * r3);
  }
  SampledJerk out;
  out.platform = *std::max_element(jp.begin(), jp.end());
  out.slider = *std::max_element(js.begin(), js.end());
  std::sort(jp.begin(), jp.end());
  std::sort(js.begin(), js.end());
  out.platform_p99 = jp[jp.size() * 99 / 100];
  out.slider_p99 = js[js.size() * 99 / 100];
  return out;
}

const Vec3 kPick(-0.1525, 0, -0.98), kPlace(0.1525, 0, -0.98);

// The jerk limit holds for the platform and each slider at every 1 kHz
// sample, corner blends included (before: 4615 m/s³ for the platform and
// 5046 for a slider at the blends of the standard cycle under 2000).
TEST(JerkLimitedSamples, PlatformAndSliderJerkWithinTheLimitAtEverySampleBlendsIncluded) {
  const Robot robot = reference_robot();
  PickPlace pp;
  pp.pick = kPick;
  pp.place = kPlace;
  for (double jerk : {2000.0, 500.0}) {
    MovePlanOptions opt;
    opt.profile = Profile::JerkLimited;
    opt.jerk = jerk;
    const MovePlan plan = plan_moves(robot, kPick, pick_place_moves(pp), opt, 0.1);
    Robot loaded = robot;
    loaded.m_load = 0.1;
    for (double phase : {0.0, 0.3e-3, 0.6e-3}) {
      const SampledJerk j = sampled_jerk(loaded, plan, phase, 1000);
      EXPECT_LE(j.platform, jerk * 1.001) << "phase " << phase;
      EXPECT_LE(j.slider, jerk * 1.001) << "phase " << phase;
      EXPECT_GT(std::max(j.platform, j.slider), 0.95 * jerk);  // the limit is used, not left idle
    }
    std::printf("jerk %.0f: cycle %.4f s\n", jerk, plan.duration());
  }
}

// The same on a three-dimensional path with corners of other angles.
TEST(JerkLimitedSamples, HoldsOnAThreeDimensionalPath) {
  const Robot robot = reference_robot();
  const std::vector<Move> moves{{Vec3(-0.10, 0.08, -0.98), 0.04, 0, 0}, {Vec3(0.12, 0.10, -1.02), 0.03, 0, 0},
                                {Vec3(0.0, 0.0, -0.95), 0, 0, 0}};
  MovePlanOptions opt;
  opt.profile = Profile::JerkLimited;
  const MovePlan plan = plan_moves(robot, Vec3(0.05, -0.12, -0.92), moves, opt);
  const SampledJerk j = sampled_jerk(robot, plan, 0.0, 1000);
  EXPECT_LE(j.platform, opt.jerk * 1.001);
  EXPECT_LE(j.slider, opt.jerk * 1.001);
}

// A low jerk limit only slows the motion down (it was refused below ~100 m/s³).
TEST(JerkLimitedSamples, ALowJerkLimitPlansSlowerWithinIt) {
  const Robot robot = reference_robot();
  PickPlace pp;
  pp.pick = kPick;
  pp.place = kPlace;
  double last = 0;
  for (double jerk : {200.0, 50.0, 10.0}) {
    MovePlanOptions opt;
    opt.profile = Profile::JerkLimited;
    opt.jerk = jerk;
    const MovePlan plan = plan_moves(robot, kPick, pick_place_moves(pp), opt);
    EXPECT_GT(plan.duration(), last);
    last = plan.duration();
    const SampledJerk j = sampled_jerk(robot, plan, 0.0, 1000);
    EXPECT_LE(std::max(j.platform, j.slider), jerk * 1.001) << "jerk " << jerk;
  }
}

}  // namespace
