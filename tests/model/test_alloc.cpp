// The per-cycle model path allocates nothing: 10,000 calls of IK + J +
// inverse dynamics + M/c/G + FK with global allocation counting, and Eigen's
// own runtime check armed (EIGEN_RUNTIME_NO_MALLOC).
#include <gtest/gtest.h>

#include <cstdlib>

#include "support/count_allocations.hpp"
#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/trajectory/torque_sample.hpp"

using namespace lindelta;

TEST(Allocation, CounterSeesAllocations) {  // the counter itself works
  const test::AllocationScope scope;
  int* volatile p = new int(3);  // volatile: the pair may not be elided
  void* volatile q = std::malloc(16);
  delete p;
  std::free(q);
  EXPECT_EQ(scope.count(), 2u);
  // Over-aligned types (Eigen's, with AVX) and aligned C allocations count too.
  struct alignas(64) Wide { double x[8]; };
  Wide* volatile w = new Wide{};
  delete w;
  void* r = nullptr;
  EXPECT_EQ(posix_memalign(&r, 64, 128), 0);
  std::free(r);
  void* volatile s = std::aligned_alloc(64, 128);
  std::free(s);
  EXPECT_EQ(scope.count(), 5u);
}

TEST(Allocation, ModelCycleAllocatesNothing) {
  const SpiralPath path = *paper_trajectory("load-x");
  Robot robot = reference_robot();
  robot.m_load = *path.payload();
  Data data, measured;
  TorqueSample s;
  double checksum = 0;
  int ok = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  const test::AllocationScope scope;
  for (int k = 0; k < 10000; ++k) {
    const TrajectoryPoint pt = sample(path, (k % 2001) * 0.001);
    ok += inverse_kinematics(robot, data, pt.p) == Status::Ok;
    ok += jacobian(robot, data) == Status::Ok;
    ok += velocity(robot, data, pt.v) == Status::Ok;
    ok += acceleration(robot, data, pt.a) == Status::Ok;
    ok += inverse_dynamics(robot, data) == Status::Ok;
    joint_terms(robot, data);
    ok += joint_state(robot, measured, data.d, data.d_dot) == Status::Ok;  // FK of the "measured" state
    joint_terms(robot, measured);
    ok += evaluate(robot, data, pt, s) == Status::Ok;
    checksum += data.tau.sum() + data.M.trace() + data.c.sum() + data.G.sum() + measured.M.trace();
  }
  const std::size_t allocations = scope.count();
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(ok, 7 * 10000);
  EXPECT_TRUE(std::isfinite(checksum));
}
