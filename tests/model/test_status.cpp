// Bad inputs come back as a status naming the chain, never as a NaN answer.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"

using namespace lindelta;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Status, UnreachablePoseNamesTheChain) {
  Robot robot = reference_robot();
  Data data;
  EXPECT_EQ(inverse_kinematics(robot, data, Vec3(0, 0, -2.0)), Status::Unreachable);
  EXPECT_GE(data.chain, 0);
  EXPECT_EQ(inverse_dynamics(robot, data, Vec3(0, 0, -2.0), Vec3::Zero(), Vec3::Zero()),
            Status::Unreachable);
  for (int i = 0; i < 3; ++i) {  // only chain i's link is too short to reach P
    Robot shorter = robot;
    shorter.chain[i].l = 0.1;
    EXPECT_EQ(inverse_kinematics(shorter, data, Vec3(0, 0, -0.9)), Status::Unreachable);
    EXPECT_EQ(data.chain, i);
  }
}

TEST(Status, OutsideRailTravelNamesTheChain) {
  const Robot robot = reference_robot();
  Data data;
  ASSERT_EQ(inverse_kinematics(robot, data, Vec3(0, 0, -0.75)), Status::Ok);
  // Toward +x and up: slider 1 rises above d_min while 2 and 3 stay on their rails.
  const Status st = inverse_kinematics(robot, data, Vec3(0.25, 0, -0.72));
  EXPECT_EQ(st, Status::OutOfTravel);
  EXPECT_EQ(data.chain, 0);
  EXPECT_LT(data.d[0], robot.chain[0].d_min);
  EXPECT_GE(data.d[1], robot.chain[1].d_min);
  Robot short_rails = robot;
  short_rails.chain[2].d_max = 0.45;
  EXPECT_EQ(inverse_kinematics(short_rails, data, Vec3(0, 0, -0.9)), Status::OutOfTravel);
  EXPECT_EQ(data.chain, 2);
}

TEST(Status, SingularWhenLinksNearlyCoplanar) {
  const Robot robot = reference_robot();
  Data data;
  ASSERT_EQ(inverse_kinematics(robot, data, Vec3(0, 0, -1.2)), Status::Ok);  // reachable, in travel
  EXPECT_EQ(jacobian(robot, data), Status::Singular);
  EXPECT_LT(data.margins.det_Jx, robot.singular.min_det_Jx);
  EXPECT_EQ(kinematics(robot, data, Vec3(0, 0, -1.2), Vec3::Zero(), Vec3::Zero()), Status::Singular);
}

int argmin(const Vec3& v) {
  int k = 0;
  v.minCoeff(&k);
  return k;
}

TEST(Status, SingularNearTheDeadPointNamesTheChain) {
  Robot robot = reference_robot();
  Data data;
  const Vec3 P(0.3, 0.05, -0.95);
  ASSERT_EQ(inverse_kinematics(robot, data, P), Status::Ok);
  EXPECT_EQ(jacobian(robot, data), Status::Ok);
  const int worst = argmin(data.es);
  EXPECT_EQ(data.margins.min_transmission_chain, worst);
  robot.singular.min_transmission = data.margins.min_transmission + 1e-3;  // a stricter machine
  EXPECT_EQ(jacobian(robot, data), Status::Singular);
  EXPECT_EQ(data.chain, worst);
  // e·s → 0 as Δ → 0: bisect to the reach limit along +x (rails long enough).
  Robot open = reference_robot();
  for (auto& ch : open.chain) ch.d_max = 5.0;
  double lo = 0.3, hi = 1.5;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (inverse_kinematics(open, data, Vec3(mid, 0.05, -0.95)) == Status::Unreachable ? hi : lo) = mid;
  }
  ASSERT_EQ(inverse_kinematics(open, data, Vec3(lo, 0.05, -0.95)), Status::Ok);
  EXPECT_LT(data.es.minCoeff(), 1e-3);
  EXPECT_EQ(jacobian(open, data), Status::Singular);
  EXPECT_EQ(data.chain, argmin(data.es));
}

TEST(Status, NonFiniteInputsAreRejected) {
  const Robot robot = reference_robot();
  Data data;
  const Vec3 P(0, 0, -0.9);
  for (double bad : {kNaN, kInf, -kInf}) {
    for (int k = 0; k < 3; ++k) {
      Vec3 v = Vec3::Zero();
      v[k] = bad;
      EXPECT_EQ(inverse_kinematics(robot, data, P + v), Status::NonFinite);
      EXPECT_EQ(kinematics(robot, data, P, v, Vec3::Zero()), Status::NonFinite);
      EXPECT_EQ(kinematics(robot, data, P, Vec3::Zero(), v), Status::NonFinite);
      EXPECT_EQ(inverse_dynamics(robot, data, P, Vec3::Zero(), Vec3::Zero(), v), Status::NonFinite);
      EXPECT_EQ(joint_state(robot, data, Vec3(0.5, 0.5, 0.5), v), Status::NonFinite);
      EXPECT_EQ(forward_kinematics(robot, data, Vec3(0.5, 0.5, 0.5) + v), Status::NonFinite);
    }
  }
}

TEST(Status, OkResultsAreFinite) {
  const Robot robot = reference_robot();
  Data data;
  ASSERT_EQ(inverse_dynamics(robot, data, Vec3(0.05, -0.02, -0.93), Vec3(0.1, 0.2, -0.1),
                             Vec3(1, -2, 0.5)), Status::Ok);
  joint_terms(robot, data);
  EXPECT_TRUE(data.tau.allFinite());
  EXPECT_TRUE(data.M.allFinite());
  EXPECT_TRUE(data.c.allFinite());
  EXPECT_TRUE(data.G.allFinite());
  EXPECT_EQ(to_string(Status::Unreachable), "unreachable (link too short)");
}

}  // namespace
