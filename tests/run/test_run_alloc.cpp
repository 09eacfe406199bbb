// The whole cycle allocates nothing: 10,000 cycles of TPDO decode, model,
// control law, RPDO encode, SYNC and ring push (plus the simulated drives and
// robot), counted on the cycle's thread; the logger thread may allocate.
#include <gtest/gtest.h>

#include "../support/count_allocations.hpp"
#include "lindelta/config/load.hpp"
#include "lindelta/motion_check.hpp"
#include "lindelta/run/cycle.hpp"
#include "lindelta/run/sim_rig.hpp"

using namespace lindelta;

namespace {

void expect_allocation_free_cycle(DriveMode mode) {
  lindelta::Setup setup = load_setup(std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml");
  setup.config.mode = mode;
  const SpiralPath path = *paper_trajectory("load-x");
  setup.robot.m_load = path.payload;
  run::SimRig rig(setup.robot, setup.config, Vec3(0, 0, -0.85));
  canopen::Master master(rig.master_bus(), canopen::make_master_config(setup.config, setup.robot));
  master.configure();
  master.start();
  const std::string csv = ::testing::TempDir() + "/alloc-run.csv";
  run::RecordLogger logger(csv, 1 << 15);
  run::CycleController ctl(setup.robot, setup.config, master, &logger);
  const double T = 1.0 / setup.config.cycle_rate;
  const auto tick = [&](double t) {
    const auto& st = ctl.step(rig.hub().now(), t, 0);
    rig.advance(T);
    return st;
  };
  for (int k = 0; k < 50 && !ctl.state().feedback; ++k) tick(0);
  ASSERT_TRUE(ctl.state().feedback);
  const Motion motion = plan_motion(setup.robot, Vec3(0, 0, -0.85), path, path.duration, setup.config.cycle_rate,
                                    setup.config.limits, ctl.torque_limit());
  ctl.set_motion(&motion);
  ctl.command(run::Command::Enable);
  for (int k = 0; k < 200 && !ctl.state().all_enabled; ++k) tick(0);
  ASSERT_TRUE(ctl.state().all_enabled);
  ctl.command(run::Command::Move);
  tick(0);  // first Move cycle outside the count: nothing lazy left

  Eigen::internal::set_is_malloc_allowed(false);
  const test::ThreadAllocationScope scope;
  for (int k = 1; k <= 10000; ++k) {
    const auto& st = tick(k * T);
    if (st.fault) break;
  }
  const std::size_t n = scope.count();
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_FALSE(ctl.state().fault) << ctl.state().reason;
  EXPECT_EQ(n, 0u) << "allocations in 10,000 cycles";
  EXPECT_GE(ctl.cycles(), 10000u);
  logger.finish();
  EXPECT_EQ(logger.dropped(), 0u);
  EXPECT_GE(logger.rows().size(), 10000u);  // the ring really carried the rows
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
