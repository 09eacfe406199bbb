// The regressor is on the model's per-cycle footing: 10,000 evaluations from
// joint states allocate nothing (global counting + EIGEN_RUNTIME_NO_MALLOC).
#include <gtest/gtest.h>

#include "support/count_allocations.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/model/regressor.hpp"
#include "lindelta/trajectory/paper_trajectory.hpp"

using namespace lindelta;

TEST(Allocation, RegressorAllocatesNothing) {
  const SpiralPath path = *paper_trajectory("load-y");
  const Robot robot = reference_robot();
  Data data, joint;
  Regressor Y;
  double checksum = 0;
  int ok = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  const test::AllocationScope scope;
  for (int k = 0; k < 10000; ++k) {
    const TrajectoryPoint pt = sample(path, (k % 2001) * 0.001);
    ok += kinematics(robot, data, pt.p, pt.v, pt.a) == Status::Ok;
    regressor(robot, data, Y);
    checksum += Y.sum();
    ok += joint_regressor(robot, joint, data.d, data.d_dot, data.d_ddot, Y) == Status::Ok;
    checksum += Y.sum();
  }
  const std::size_t allocations = scope.count();
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(ok, 2 * 10000);
  EXPECT_TRUE(std::isfinite(checksum));
}
