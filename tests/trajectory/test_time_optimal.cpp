// The time-optimal scaling: the torque is the linear form the solver uses,
// every time-scaled derivative is that of the position (finite differences),
// no limit is exceeded at any 1 kHz sample, and some limit is active almost
// all the time (nothing is left on the table).
#include <gtest/gtest.h>

#include <random>

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/trajectory/time_optimal.hpp"
#include "lindelta/trajectory/time_scaled_path.hpp"
#include "lindelta/trajectory/torque_sample.hpp"
#include "paths.hpp"

using namespace lindelta;

namespace {

Robot loaded(double kg) {
  Robot r = reference_robot();
  r.m_load = kg;
  return r;
}

TEST(TorqueProblem, TorqueAlongThePathIsLinearInPathAccelerationAndSpeedSquared) {
  const Robot robot = loaded(0.1);
  const auto path = test::diagonal_3d();
  const std::vector<double> grid = default_grid(*path);
  const ScalingProblem pb = torque_problem(robot, *path, MotionLimits{}, grid);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-40, 40), v(0, 3);
  Data data;
  for (std::size_t k = 0; k < grid.size(); k += 17) {
    const PathPoint pp = path->eval(grid[k]);
    const double sdd = u(rng), sd = v(rng);
    ASSERT_EQ(inverse_dynamics(robot, data, pp.p, pp.dp * sd, pp.dp * sdd + pp.ddp * sd * sd), Status::Ok);
    for (int i = 0; i < 3; ++i) {
      const ScalingRow& r = pb.rows[k * 6 + i];
      EXPECT_NEAR(r.alpha * sdd + r.beta * sd * sd + r.gamma, data.tau[i], 1e-12 * (1 + std::abs(data.tau[i])));
      const ScalingRow& a = pb.rows[k * 6 + 3 + i];
      EXPECT_NEAR(a.alpha * sdd + a.beta * sd * sd + a.gamma, data.d_ddot[i], 1e-11 * (1 + std::abs(data.d_ddot[i])));
    }
  }
}

struct Worst {
  double torque = 0, speed = 0, accel = 0;
};

// The exact model at t = phase + k·1 ms over the whole trajectory.
Worst worst_at_samples(const Robot& robot, const Trajectory& tr, const MotionLimits& lim, double phase) {
  Worst w;
  Data data;
  TorqueSample s;
  for (double t = phase; t <= tr.duration(); t += 1e-3) {
    EXPECT_EQ(evaluate(robot, data, tr.sample(t), s), Status::Ok) << "t = " << t;
    for (int i = 0; i < 3; ++i) {
      w.torque = std::max(w.torque, std::abs(s.tau[i]) / lim.max_torque[i]);
      w.speed = std::max(w.speed, std::abs(s.d_dot[i]) / lim.max_velocity);
      w.accel = std::max(w.accel, std::abs(s.d_ddot[i]) / lim.max_acceleration);
    }
  }
  return w;
}

TEST(TimeOptimal, NoLimitExceededAtAnySampleAndOneIsAlwaysActive) {
  for (const auto& path : {test::standard_half(), test::diagonal_3d()}) {
    for (double payload : {0.0, 0.5}) {
      const Robot robot = loaded(payload);
      MotionLimits lim;
      lim.max_torque = Vec3(1.91, 1.7, 1.8);
      const ScalingProblem pb = torque_problem(robot, *path, lim, default_grid(*path));
      const TimeScaledPath tr(path, solve_time_optimal(pb), payload);
      for (double phase : {0.0, 0.25e-3, 0.5e-3, 0.75e-3}) {
        const Worst w = worst_at_samples(robot, tr, lim, phase);
        EXPECT_LT(w.torque, 1.005);
        EXPECT_LT(w.speed, 1.005);
        EXPECT_LT(w.accel, 1.005);
        EXPECT_GT(std::max({w.torque, w.speed, w.accel}), 0.999);
      }
      // Time-optimal: at (nearly) every instant some limit is at or near its
      // bound (with s̈ constant over each grid interval, a limit that depends
      // on the position along the path is only met at the interval's ends).
      Data data;
      TorqueSample s;
      int idle = 0, n = 0;
      for (double t = 1e-4; t < tr.duration(); t += 1e-4, ++n) {
        ASSERT_EQ(evaluate(robot, data, tr.sample(t), s), Status::Ok);
        double r = 0;
        for (int i = 0; i < 3; ++i)
          r = std::max({r, std::abs(s.tau[i]) / lim.max_torque[i], std::abs(s.d_dot[i]) / lim.max_velocity,
                        std::abs(s.d_ddot[i]) / lim.max_acceleration});
        idle += r < 0.9;
      }
      EXPECT_LT(idle, n / 25) << "below every limit for " << idle << " of " << n << " samples";
    }
  }
}

TEST(TimeOptimal, EveryTimeScaledDerivativeIsThatOfThePosition) {
  const Robot robot = loaded(0.1);
  const auto path = test::standard_half();
  const SpeedProfile prof = solve_time_optimal(torque_problem(robot, *path, MotionLimits{}, default_grid(*path)));
  const TimeScaledPath tr(path, prof, 0.1);
  const double h = 1e-7;
  int checked = 0;
  for (double t = 1e-3; t < tr.duration() - 1e-3; t += 0.7e-3) {
    // P̈ is piecewise continuous (s̈ constant between grid points): skip knots within h.
    const auto it = std::lower_bound(prof.t.begin(), prof.t.end(), t - h);
    if (it != prof.t.end() && *it <= t + h) continue;
    const TrajectoryPoint a = tr.sample(t - h), b = tr.sample(t + h), c = tr.sample(t);
    EXPECT_LT(((b.p - a.p) / (2 * h) - c.v).norm(), 1e-6 * (1 + c.v.norm())) << "t = " << t;
    EXPECT_LT(((b.v - a.v) / (2 * h) - c.a).norm(), 1e-5 * (1 + c.a.norm())) << "t = " << t;
    // And the speed profile itself: ṡ and s̈ from s.
    const PathState sa = prof.at(t - h), sb = prof.at(t + h), sc = prof.at(t);
    EXPECT_NEAR((sb.s - sa.s) / (2 * h), sc.v, 1e-6);
    EXPECT_NEAR((sb.v - sa.v) / (2 * h), sc.a, 1e-5 * (1 + std::abs(sc.a)));
    ++checked;
  }
  EXPECT_GT(checked, 200);
  // Rest at both ends, the whole path travelled.
  EXPECT_EQ(tr.sample(0).v.norm(), 0.0);
  EXPECT_EQ(tr.sample(tr.duration()).v.norm(), 0.0);
  EXPECT_LT((tr.sample(tr.duration()).p - path->back()).norm(), 1e-12);
}

TEST(TimeOptimal, MoreTorqueIsFasterAndTooLittleIsRefusedNamingWhere) {
  const Robot robot = loaded(0.1);
  const auto path = test::standard_half();
  MotionLimits lo, hi;
  lo.max_torque = Vec3::Constant(1.0);
  hi.max_torque = Vec3::Constant(3.0);
  hi.max_acceleration = lo.max_acceleration = 1e3;
  hi.max_velocity = lo.max_velocity = 10;
  const double T_lo = solve_time_optimal(torque_problem(robot, *path, lo, default_grid(*path))).duration();
  const double T_hi = solve_time_optimal(torque_problem(robot, *path, hi, default_grid(*path))).duration();
  EXPECT_LT(T_hi, 0.7 * T_lo);
  // Gravity alone needs about 0.3 N·m at rest here: 0.1 N·m cannot hold the platform.
  MotionLimits weak;
  weak.max_torque = Vec3::Constant(0.1);
  try {
    solve_time_optimal(torque_problem(robot, *path, weak, default_grid(*path)));
    FAIL() << "a path was scaled with less torque than gravity needs";
  } catch (const InfeasibleError& e) {
    EXPECT_NE(std::string(e.what()).find("even at rest"), std::string::npos) << e.what();
  }
}

TEST(TorqueProblem, AnUnreachablePointIsAnErrorNamingIt) {
  const auto path = std::make_shared<BlendedPath>(std::vector<Vec3>{{0, 0, -0.95}, {0.6, 0, -0.95}},
                                                  std::vector<double>{0, 0});
  try {
    torque_problem(reference_robot(), *path, MotionLimits{}, default_grid(*path));
    FAIL() << "a path out of reach was accepted";
  } catch (const PathError& e) {
    EXPECT_GT(e.s, 0.1);
    EXPECT_NE(e.status, Status::Ok);
    EXPECT_GT(e.point.x(), 0.1);
    EXPECT_NE(std::string(e.what()).find("at ("), std::string::npos) << e.what();
  }
}

TEST(CartesianProblem, KeepsTheSpeedAndTheAccelerationNorm) {
  const auto path = test::standard_half();
  const SpeedProfile prof = solve_time_optimal(cartesian_problem(*path, 1.5, 20.0, default_grid(*path)));
  const TimeScaledPath tr(path, prof);
  double v = 0, a = 0;
  for (double t = 0; t <= tr.duration(); t += 1e-4) {
    const TrajectoryPoint p = tr.sample(t);
    v = std::max(v, p.v.norm());
    a = std::max(a, p.a.norm());
  }
  EXPECT_LT(v, 1.5 * 1.005);
  EXPECT_GT(v, 1.5 * 0.99);
  EXPECT_LT(a, 20.0 * 1.005);
  EXPECT_GT(a, 20.0 * 0.97);  // the inscribed 16-gon gives up at most 2 %
}

}  // namespace
