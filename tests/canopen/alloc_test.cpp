// Zero heap allocations on the master's cycle path, counted by the shared
// counter (support/count_allocations: every operator new, the malloc family,
// aligned and posix_memalign allocations).
#include <gtest/gtest.h>

#include "rig.hpp"
#include "support/count_allocations.hpp"

using namespace lindelta;
using lindelta::canopen::DriveMode;
using lindelta::test::Rig;
using lindelta::test::rig_config;

TEST(Allocations, CountingWorks) {
  const test::AllocationScope scope;
  auto* volatile v = new std::vector<int>(100);
  delete v;
  EXPECT_GE(scope.count(), 2u);
}

TEST(Allocations, NoneOverTenThousandCyclesIncludingAFaultAndReset) {
  canopen::Emcy warning;
  warning.code = 0x4210;
  warning.register_ = canopen::error_register::temperature;
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  double start = rig.proxy(0).feedback().position;
  const test::AllocationScope scope;
  for (int k = 0; k < 10000; ++k) {
    if (k == 3000) rig.drive(1).inject_fault(0x2310);
    if (k == 3010) rig.proxy(1).request_fault_reset();
    if (k == 3020) rig.proxy(1).request_enable();
    if (k == 5000) rig.master_ep.deliver(canopen::encode_emcy(1, warning));   // recorded, not fatal
    if (k == 5001) rig.master_ep.deliver(canopen::encode_emcy(1, canopen::Emcy{}));  // error reset
    if (k == 6000) rig.drive(2).set_heartbeat(false);
    rig.cycle([&] {
      for (std::size_t i = 0; i < rig.master->size(); ++i)
        rig.proxy(static_cast<int>(i)).set_position(start + 1e-6 * (k % 1000), 0.0);
      (void)rig.master->healthy();
      (void)rig.master->reason();
    });
  }
  EXPECT_EQ(scope.count(), 0u);
  // The run did what it should (so the zero above counts for something).
  EXPECT_EQ(rig.master->stats().cycles, 10000u + 4u);
  EXPECT_TRUE(rig.proxy(0).healthy()) << rig.proxy(0).reason();
  EXPECT_TRUE(rig.proxy(1).enabled());
  EXPECT_TRUE(rig.proxy(2).health().heartbeat_lost);
  EXPECT_GE(rig.master->emcy_count(), 4u);  // the fault's, its reset's, the warning, its reset
  EXPECT_FALSE(rig.proxy(0).health().emcy_warning);
}

// A whole homing in the cycle (SDO set-up, the edge, bits 10/12/13, the mode
// given back), a failed one (bit 13, its message formatted) and a lost
// reference: none allocates.
TEST(Allocations, NoneWhileHomingFailingAndLosingTheReference) {
  auto cfg = rig_config(DriveMode::Csp);
  std::vector<sim::DriveParams> params;
  for (auto& a : cfg.axes) {
    a.encoder = canopen::EncoderKind::Incremental;
    a.homing_method = 21;
    sim::DriveParams p = test::rig_drive(a.node_id);
    p.encoder = canopen::EncoderKind::Incremental;
    p.rail.home = {true, 1.0, false};
    params.push_back(p);
  }
  cfg.homing.jump_speed = 1.0;
  Rig rig(cfg, params);
  for (int i = 0; i < 3; ++i) rig.drive(i).set_feedback(1.5, 0, 0);
  rig.bring_up();
  rig.drive(2).set_homing_error_after(0.1);
  const test::AllocationScope scope;
  for (std::size_t i = 0; i < 3; ++i) ASSERT_TRUE(rig.master->begin_homing(i, rig.hub.now()));
  bool started = false, off = false;
  for (int k = 0; k < 20000 && rig.master->homing_active(); ++k) {
    rig.cycle();
    if (!started && rig.proxy(0).homing().phase == canopen::HomingPhase::Ready &&
        rig.proxy(1).homing().phase == canopen::HomingPhase::Ready &&
        rig.proxy(2).homing().phase == canopen::HomingPhase::Ready) {
      for (int i = 0; i < 3; ++i) {
        rig.proxy(i).request_enable();
        rig.master->start_homing(static_cast<std::size_t>(i));
      }
      started = true;
    }
    if (!off && rig.proxy(0).homing().attained && rig.proxy(1).homing().attained) {
      for (int i = 0; i < 3; ++i) rig.proxy(i).request_disable_voltage();
      off = true;
    }
  }
  rig.drive(0).inject_fault(0x7305);  // encoder: the reference is lost
  for (int k = 0; k < 20; ++k) rig.cycle();
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_TRUE(rig.proxy(1).homing().attained && rig.proxy(1).homing().restored);
  EXPECT_TRUE(rig.proxy(2).homing().failed) << rig.proxy(2).homing().reason;
  EXPECT_FALSE(rig.proxy(0).referenced());
  EXPECT_TRUE(rig.proxy(1).referenced());
}
