// The whole cycle allocates nothing: 10,000 cycles of TPDO decode, model,
// control law, RPDO encode, SYNC and ring push (plus the simulated drives and
// robot), counted on the cycle's thread; the logger thread may allocate.
#include <gtest/gtest.h>

#include "support/count_allocations.hpp"
#include "support/sim_cycle_fixture.hpp"

using namespace lindelta;

namespace {

void expect_allocation_free_cycle(DriveMode mode) {
  test::SimCycleFixture fx(mode, "load-x", ::testing::TempDir() + "/alloc-run.csv", true);
  fx.tick(0);  // first Move cycle outside the count: nothing lazy left

  Eigen::internal::set_is_malloc_allowed(false);
  const test::ThreadAllocationScope scope;
  for (int k = 1; k <= 10000; ++k) {
    if (fx.tick(k * fx.T).fault) break;
  }
  const std::size_t n = scope.count();
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_FALSE(fx.ctl->state().fault) << fx.ctl->state().reason;
  EXPECT_EQ(n, 0u) << "allocations in 10,000 cycles";
  EXPECT_GE(fx.ctl->cycles(), 10000u);
  fx.logger->finish();
  EXPECT_EQ(fx.logger->dropped(), 0u);
  EXPECT_GE(fx.logger->rows().size(), 10000u);  // the ring really carried the rows
}

TEST(Allocation, ThreadCounterSeesThisThreadOnly) {
  const test::ThreadAllocationScope scope;
  int* volatile p = new int(1);
  delete p;
  EXPECT_EQ(scope.count(), 1u);
}

TEST(Allocation, WholeCycleCspAllocatesNothing) { expect_allocation_free_cycle(DriveMode::Csp); }
TEST(Allocation, WholeCycleCstAllocatesNothing) { expect_allocation_free_cycle(DriveMode::Cst); }

}  // namespace
