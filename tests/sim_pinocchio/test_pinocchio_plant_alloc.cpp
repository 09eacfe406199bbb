// The controller allocates nothing while it drives the Pinocchio machine:
// 3,000 cycles of Controller read / update / write moving load-x, counted on
// the cycle's thread around the controller's calls only. The Pinocchio plant itself does
// allocate (Pinocchio 4.1's constraintDynamics rebuilds a block-diagonal
// matrix in ConstraintCholeskyDecomposition::updateDamping on every call);
// it stands in for the machine, is not part of the controller, and its count
// per period is printed so that a change shows.
#include <gtest/gtest.h>

#include <cstdio>

#include "lindelta/sim/pinocchio_plant.hpp"
#include "support/count_allocations.hpp"
#include "support/sim_cycle_fixture.hpp"

using namespace lindelta;

TEST(PinocchioPlantAllocation, TheControllerAllocatesNothingDrivingThePinocchioMachine) {
  sim::use_pinocchio_engine();
  test::SimCycleFixture fx(DriveMode::Csp, "load-x", "/dev/null", false, -0.85, "", sim::Engine::Pinocchio);
  ASSERT_EQ(fx.rig->plant().engine(), "pinocchio");
  fx.tick();
  std::size_t controller = 0, plant = 0;
  constexpr int kCycles = 3000;
  for (int k = 1; k <= kCycles; ++k) {
    Eigen::internal::set_is_malloc_allowed(false);
    const test::ThreadAllocationScope c;
    const can::Nanos now = fx.rig->now();
    fx.ctl->read(now);
    fx.ctl->update(now);
    fx.ctl->write(now);
    controller += c.count();
    Eigen::internal::set_is_malloc_allowed(true);
    if (fx.ctl->cycle_state().fault) break;
    const test::ThreadAllocationScope p;
    fx.rig->advance(fx.T);
    plant += p.count();
  }
  EXPECT_FALSE(fx.ctl->cycle_state().fault) << fx.ctl->cycle_state().reason;
  EXPECT_GE(fx.ctl->cycles(), static_cast<std::uint64_t>(kCycles));
  EXPECT_EQ(controller, 0u) << "allocations in the controller's read / update / write over 3,000 cycles";
  std::printf("the Pinocchio plant: %.1f allocations per period (%d substeps × 4 RK4 stages × constraintDynamics)\n",
              static_cast<double>(plant) / kCycles, fx.setup.config.sim.substeps);
  EXPECT_LT(fx.rig->plant().drift().max_position, 1e-9);
}
