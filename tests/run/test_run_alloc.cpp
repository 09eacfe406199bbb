// The whole cycle allocates nothing: 10,000 cycles of TPDO decode, model,
// control law, RPDO encode, SYNC and ring push (plus the simulated drives and
// robot), counted on the cycle's thread; the logger thread may allocate. Also
// with a bus log (--bus-log): every frame into its ring, its own thread writing.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

#include "support/count_allocations.hpp"
#include "support/sim_cycle_fixture.hpp"

using namespace lindelta;

namespace {

void expect_allocation_free_cycle(DriveMode mode) {
  test::SimCycleFixture fx(mode, "load-x", ::testing::TempDir() + "/alloc-run.csv", true);
  fx.tick();  // first Move cycle outside the count: nothing lazy left

  Eigen::internal::set_is_malloc_allowed(false);
  const test::ThreadAllocationScope scope;
  for (int k = 1; k <= 10000; ++k) {
    if (fx.tick().fault) break;
  }
  const std::size_t n = scope.count();
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_FALSE(fx.ctl->cycle_state().fault) << fx.ctl->cycle_state().reason;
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

TEST(Allocation, WholeCycleWithBusLogAllocatesNothing) {
  const std::string log = ::testing::TempDir() + "/alloc-bus.log";
  test::SimCycleFixture fx(DriveMode::Csp, "load-x", "/dev/null", false, -0.85, log);
  fx.tick();

  Eigen::internal::set_is_malloc_allowed(false);
  const test::ThreadAllocationScope scope;
  for (int k = 1; k <= 10000; ++k) {
    if (fx.tick().fault) break;
    // Unpaced, as the run's loop does: wait for the writer rather than lose frames.
    while (fx.bus_log->backlog() > fx.bus_log->capacity() / 2) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  const std::size_t n = scope.count();
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_FALSE(fx.ctl->cycle_state().fault) << fx.ctl->cycle_state().reason;
  EXPECT_EQ(n, 0u) << "allocations in 10,000 cycles with a bus log";
  fx.bus_log->finish();
  EXPECT_FALSE(fx.bus_log->failed()) << fx.bus_log->error();
  EXPECT_EQ(fx.bus_log->dropped(), 0u);
  EXPECT_GE(fx.bus_log->frames_written(), 7u * 10000u);  // RPDO and TPDO per drive and a SYNC, per cycle
  std::FILE* f = std::fopen(log.c_str(), "r");
  ASSERT_NE(f, nullptr);
  char line[128];
  std::size_t syncs = 0;
  while (std::fgets(line, sizeof line, f)) syncs += std::strstr(line, " sim 080#") != nullptr;
  std::fclose(f);
  EXPECT_GE(syncs, 10001u);
  std::remove(log.c_str());
}
TEST(Allocation, WholeCycleCstAllocatesNothing) { expect_allocation_free_cycle(DriveMode::Cst); }

}  // namespace
