// τ = Y(d, ḋ, d̈) θ: the regressor against inverse_dynamics for random θ
// (friction included) at random states, on the reference robot and on a
// non-symmetric one, by both routes (platform state and joint state).
#include <gtest/gtest.h>

#include <random>

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/model/regressor.hpp"

using namespace lindelta;

namespace {

Robot skewed_robot(unsigned seed) {
  Robot robot = reference_robot();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> n(-1.0, 1.0);
  for (int i = 0; i < 3; ++i) {
    Chain& ch = robot.chain[i];
    ch.f0 += 0.01 * Vec3(n(rng), n(rng), n(rng));
    ch.s = (ch.s + 0.05 * Vec3(n(rng), n(rng), n(rng))).normalized();
    ch.b += 0.005 * Vec3(n(rng), n(rng), n(rng));
    ch.l *= 1.0 + 0.01 * n(rng);
    robot.drive[i].r *= 1.0 + 0.05 * n(rng);
    robot.drive[i].w_c = 0.02 + 0.05 * (1 + n(rng));
  }
  return robot;
}

DynParams random_params(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.2, 2.0);
  DynParams th;
  th[0] = 0.4 * u(rng);
  for (int i = 0; i < 3; ++i) {
    th[DynParamIndex::slider + i] = 0.8 * u(rng);
    th[DynParamIndex::link + i] = 0.12 * u(rng);
    th[DynParamIndex::rotor + i] = 1.67e-4 * u(rng);
    th[DynParamIndex::coulomb + i] = 0.03 * u(rng);
    th[DynParamIndex::viscous + i] = 2e-4 * u(rng);
  }
  return th;
}

struct State {
  Vec3 P, v, a;
};

State random_state(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(-0.15, 0.15), depth(-1.0, -0.8), vel(-0.8, 0.8), acc(-15, 15);
  return {Vec3(pos(rng), pos(rng), depth(rng)), Vec3(vel(rng), vel(rng), vel(rng)),
          Vec3(acc(rng), acc(rng), acc(rng))};
}

void expect_regressor_matches(Robot robot, unsigned seed) {
  std::mt19937 rng(seed);
  Data data, joint;
  Regressor Y, Yj;
  int checked = 0;
  for (int k = 0; k < 300; ++k) {
    robot.m_load = (k % 3) * 0.05;
    // m_p = θ_0 − m_load must stay a mass: the platform keeps 0.08 kg or more.
    DynParams th = random_params(rng);
    th[0] += robot.m_load;
    set_dyn_params(robot, th);
    EXPECT_LT((dyn_params(robot) - th).norm(), 1e-15 * th.norm());
    const State s = random_state(rng);
    if (kinematics(robot, data, s.P, s.v, s.a) != Status::Ok) continue;
    ASSERT_EQ(inverse_dynamics(robot, data), Status::Ok);
    regressor(robot, data, Y);
    const Vec3 tau = Y * th;
    const double scale = data.tau.cwiseAbs().maxCoeff();
    EXPECT_LT((tau - data.tau).cwiseAbs().maxCoeff(), 1e-12 * scale) << "state " << k;
    // From the joint state, as identification sees it.
    ASSERT_EQ(joint_regressor(robot, joint, data.d, data.d_dot, data.d_ddot, Yj), Status::Ok);
    EXPECT_LT((Yj - Y).cwiseAbs().maxCoeff(), 1e-10 * Y.cwiseAbs().maxCoeff()) << "state " << k;
    EXPECT_LT((Yj * th - data.tau).cwiseAbs().maxCoeff(), 1e-12 * scale) << "state " << k;
    ++checked;
  }
  EXPECT_GT(checked, 250);
}

}  // namespace

TEST(Regressor, MatchesInverseDynamicsOnTheReferenceRobot) { expect_regressor_matches(reference_robot(), 1); }

TEST(Regressor, MatchesInverseDynamicsOnANonSymmetricRobot) {
  expect_regressor_matches(skewed_robot(3), 2);
  expect_regressor_matches(skewed_robot(4), 5);
}

// Each column alone: the torque of that parameter with every other zero, a
// zero-mass robot being the model's own way of switching a body off.
TEST(Regressor, EachColumnIsThatParameterAlone) {
  Robot robot = skewed_robot(9);
  std::mt19937 rng(11);
  Data data;
  Regressor Y;
  for (int k = 0; k < 20; ++k) {
    const State s = random_state(rng);
    set_dyn_params(robot, DynParams::Ones());
    if (kinematics(robot, data, s.P, s.v, s.a) != Status::Ok) continue;
    regressor(robot, data, Y);
    for (int j = 0; j < kNumDynParams; ++j) {
      DynParams unit = DynParams::Zero();
      unit[j] = 1.0;
      set_dyn_params(robot, unit);
      ASSERT_EQ(inverse_dynamics(robot, data), Status::Ok);
      EXPECT_LT((Y.col(j) - data.tau).norm(), 1e-12 * (1.0 + data.tau.norm())) << dyn_param_name(j);
    }
  }
}

TEST(Regressor, NamesAndUnits) {
  EXPECT_EQ(dyn_param_name(0), "m_P");
  EXPECT_EQ(dyn_param_name(DynParamIndex::link + 2), "m_l3");
  EXPECT_EQ(dyn_param_name(DynParamIndex::viscous), "F_v1");
  EXPECT_EQ(dyn_param_name(16), "?");
  EXPECT_EQ(dyn_param_unit(DynParamIndex::rotor + 1), "kg·m²");
  EXPECT_EQ(dyn_param_unit(DynParamIndex::coulomb), "N·m");
}

TEST(Regressor, BadJointStateLeavesItZero) {
  const Robot robot = reference_robot();
  Data data;
  Regressor Y = Regressor::Ones();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(joint_regressor(robot, data, Vec3(0.5, 0.5, nan), Vec3::Zero(), Vec3::Zero(), Y), Status::NonFinite);
  EXPECT_TRUE(Y.isZero());
  Y.setOnes();
  EXPECT_EQ(joint_regressor(robot, data, Vec3(0.5, 0.5, 0.5), Vec3::Zero(), Vec3(0, nan, 0), Y), Status::NonFinite);
  EXPECT_TRUE(Y.isZero());
  EXPECT_EQ(joint_regressor(robot, data, Vec3(0.3, 0.9, 2.5), Vec3::Zero(), Vec3::Zero(), Y), Status::Inconsistent);
}
