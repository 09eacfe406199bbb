// The debug-only call-order check (Data::stages): this binary links the model
// compiled without NDEBUG, so a function whose inputs are missing or stale
// aborts with a message naming itself and what it needs.
#include <gtest/gtest.h>

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"

using namespace lindelta;

namespace {

const Vec3 P1(0.02, -0.03, -0.92), P2(-0.05, 0.04, -0.88), V(0.2, -0.1, 0.3), A(1.0, 2.0, -3.0);

TEST(StageCheckDeathTest, VelocityTermOnAStalePoseAborts) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const Robot robot = reference_robot();
  Data data;
  ASSERT_EQ(kinematics(robot, data, P1, V, A), Status::Ok);
  joint_terms(robot, data);
  // A new pose and its Jacobian, but no velocity there: u and ω are P1's.
  ASSERT_EQ(inverse_kinematics(robot, data, P2), Status::Ok);
  ASSERT_EQ(jacobian(robot, data), Status::Ok);
  EXPECT_DEATH(velocity_term(robot, data), "velocity_term needs velocity\\(\\) at this position first "
                                           "\\(Data holds: position jacobian\\)");
  mass_matrix(robot, data);  // needs only the Jacobian: fine
}

TEST(StageCheckDeathTest, EveryStepNeedsTheOneBefore) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const Robot robot = reference_robot();
  Data fresh;
  EXPECT_DEATH(jacobian(robot, fresh), "jacobian needs a position .* \\(Data holds: nothing\\)");
  EXPECT_DEATH(mass_matrix(robot, fresh), "mass_matrix needs jacobian\\(\\)");
  EXPECT_DEATH(gravity_term(robot, fresh), "gravity_term needs jacobian\\(\\)");
  Data data;
  ASSERT_EQ(inverse_kinematics(robot, data, P1), Status::Ok);
  EXPECT_DEATH(velocity(robot, data, V), "velocity needs jacobian\\(\\)");
  ASSERT_EQ(jacobian(robot, data), Status::Ok);
  EXPECT_DEATH(acceleration(robot, data, A), "acceleration needs velocity\\(\\)");
  EXPECT_DEATH(motor_inertia(robot, data), "motor_inertia needs mass_matrix\\(\\)");
  ASSERT_EQ(velocity(robot, data, V), Status::Ok);
  EXPECT_DEATH(inverse_dynamics(robot, data), "inverse_dynamics needs acceleration\\(\\)");
  ASSERT_EQ(acceleration(robot, data, A), Status::Ok);
  EXPECT_EQ(inverse_dynamics(robot, data), Status::Ok);
  // A new velocity makes the acceleration stale.
  ASSERT_EQ(velocity(robot, data, 2.0 * V), Status::Ok);
  EXPECT_DEATH(inverse_dynamics(robot, data), "inverse_dynamics needs acceleration\\(\\)");
}

TEST(StageCheck, TheDocumentedOrdersPass) {
  const Robot robot = reference_robot();
  Data data;
  ASSERT_EQ(inverse_dynamics(robot, data, P1, V, A), Status::Ok);
  joint_terms(robot, data);
  EXPECT_TRUE(motor_inertia(robot, data).allFinite());
  EXPECT_LT((data.M * data.d_ddot + data.c + data.G - data.tau).norm(), 1e-12 * data.tau.norm());
  Data measured;
  ASSERT_EQ(joint_state(robot, measured, data.d, data.d_dot), Status::Ok);
  joint_terms(robot, measured);
  Vec3 dd;
  EXPECT_EQ(forward_dynamics(robot, measured, data.d, data.d_dot, data.tau, dd), Status::Ok);
  EXPECT_LT((dd - data.d_ddot).norm(), 1e-9);
  EXPECT_GT(kinetic_energy(robot, measured), 0.0);
  // A failed step leaves nothing to build on.
  EXPECT_EQ(inverse_kinematics(robot, data, Vec3(0, 0, -5)), Status::Unreachable);
  EXPECT_EQ(data.stages, 0);
}

}  // namespace
