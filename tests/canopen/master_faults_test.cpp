// Unhappy paths of the master, each against a simulated drive told to misbehave.
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "lindelta/canopen/sdo_abort.hpp"
#include "rig.hpp"

using namespace lindelta;
using namespace lindelta::canopen;
using namespace std::chrono_literals;
using lindelta::test::Rig;
using lindelta::test::rig_config;

namespace {

::testing::AssertionResult contains(const std::string& s, const std::string& part) {
  if (s.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << s << "' does not contain '" << part << "'";
}

}  // namespace

TEST(MasterFaults, FullTransmitBufferIsRetried) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.master_ep.fail_next_sends(5);
  EXPECT_NO_THROW(rig.bring_up());
  ASSERT_GE(rig.enable_all(), 0);
  rig.master_ep.fail_next_sends(2);
  rig.cycle();
  EXPECT_EQ(rig.master->stats().tx_full, 2u);
  rig.cycle();
  rig.cycle();
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(rig.proxy(i).enabled());
}

TEST(MasterFaults, HeartbeatLostMidRun) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  for (int k = 0; k < 200; ++k) rig.cycle();
  ASSERT_TRUE(rig.master->healthy()) << rig.master->reason();
  rig.drive(1).set_heartbeat(false);
  int lost_at = -1;
  for (int k = 0; k < 400 && lost_at < 0; ++k) {
    rig.cycle();
    if (rig.proxy(1).health().heartbeat_lost) lost_at = k;
  }
  // Consumer time 150 ms: flagged after 150..200 ms (the last heartbeat came up to 50 ms before).
  EXPECT_GE(lost_at, 100);
  EXPECT_LE(lost_at, 160);
  EXPECT_FALSE(rig.master->healthy());
  EXPECT_TRUE(contains(rig.master->reason(), "node 2: heartbeat lost"));
  EXPECT_TRUE(rig.proxy(0).healthy());
  rig.drive(1).set_heartbeat(true);
  for (int k = 0; k < 60; ++k) rig.cycle();
  EXPECT_FALSE(rig.proxy(1).health().heartbeat_lost);
  EXPECT_FALSE(rig.proxy(1).health().heartbeat_lost);
  EXPECT_TRUE(rig.proxy(1).healthy()) << rig.proxy(1).reason();
}

TEST(MasterFaults, EmcyFaultAndFaultReset) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  rig.drive(0).inject_fault(0x2310);
  rig.cycle();  // EMCY; the drive brakes (fault reaction), then is in Fault
  rig.cycle();  // TPDO: fault
  rig.cycle();  // decoded
  const auto& p = rig.proxy(0);
  EXPECT_TRUE(p.health().emcy);
  EXPECT_TRUE(p.health().fault);
  EXPECT_EQ(p.last_emcy().code, 0x2310);
  EXPECT_EQ(p.last_emcy().register_, 0x03);
  EXPECT_TRUE(contains(p.reason(), "node 1: EMCY 0x2310 continuous over-current"));
  EXPECT_EQ(p.state(), Cia402State::Fault);
  EXPECT_EQ(p.goal(), Cia402Goal::DisableVoltage);  // never re-enables on its own
  EXPECT_TRUE(rig.proxy(1).healthy());
  // Fault reset: bit 7 clear in one frame, then set: a real rising edge.
  rig.proxy(0).request_fault_reset();
  rig.cycle();
  EXPECT_EQ(rig.drive(0).last_sync().controlword, 0x0000);
  EXPECT_EQ(rig.drive(0).state(), Cia402State::Fault);
  rig.cycle();
  EXPECT_EQ(rig.drive(0).last_sync().controlword, 0x0080);
  EXPECT_EQ(rig.drive(0).state(), Cia402State::SwitchOnDisabled);
  for (int k = 0; k < 3; ++k) rig.cycle();
  EXPECT_FALSE(rig.proxy(0).fault_reset_pending());
  EXPECT_TRUE(rig.proxy(0).healthy()) << rig.proxy(0).reason();
  EXPECT_EQ(rig.proxy(0).last_emcy().code, 0x0000);  // the drive's "error reset" EMCY
  EXPECT_GE(rig.enable_all(), 0);
}

TEST(MasterFaults, FaultThatStaysMakesTheResetFail) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  rig.drive(2).inject_fault(0x4310, true);
  rig.cycle();
  rig.cycle();
  rig.proxy(2).request_fault_reset();
  for (int k = 0; k < 600; ++k) rig.cycle();
  EXPECT_TRUE(rig.proxy(2).health().reset_failed);
  EXPECT_TRUE(contains(rig.proxy(2).reason(), "node 3: fault reset failed"));
  EXPECT_TRUE(contains(rig.proxy(2).reason(), "excess temperature drive"));
  rig.drive(2).clear_fault_condition();
  rig.proxy(2).request_fault_reset();
  for (int k = 0; k < 5; ++k) rig.cycle();
  EXPECT_TRUE(rig.proxy(2).healthy()) << rig.proxy(2).reason();
}

TEST(MasterFaults, ShortTpdoIsMalformed) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  const auto before = rig.proxy(1).feedback().tpdos;
  rig.drive(1).set_short_tpdo(true);
  rig.cycle();
  rig.cycle();
  EXPECT_TRUE(rig.proxy(1).health().malformed);
  EXPECT_EQ(rig.proxy(1).feedback().tpdos, before + 1);  // the short ones were not taken
  EXPECT_GE(rig.master->stats().malformed, 1u);
  EXPECT_TRUE(contains(rig.proxy(1).reason(), "node 2: malformed frame 0x182 with 7 data bytes"));
  for (int k = 0; k < 3; ++k) rig.cycle();
  EXPECT_TRUE(rig.proxy(1).health().pdo_timeout);
}

TEST(MasterFaults, MalformedHeartbeatAndEmcy) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  rig.master_ep.deliver(can::make_frame(0x701, 2, {0x05, 0x00}));
  rig.master_ep.deliver(can::make_frame(0x083, 1, {0x10}));
  rig.cycle();
  EXPECT_EQ(rig.master->stats().malformed, 2u);
  EXPECT_TRUE(rig.proxy(0).health().malformed);
  EXPECT_TRUE(rig.proxy(2).health().malformed);
  EXPECT_FALSE(rig.proxy(1).health().malformed);
  rig.proxy(0).clear_events();
  rig.cycle();
  EXPECT_TRUE(rig.proxy(0).healthy()) << rig.proxy(0).reason();
}

TEST(MasterFaults, UnexpectedCobIdsAreCountedAndHarmless) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  rig.master_ep.deliver(can::make_frame(0x1A5, 8));  // TPDO1 of node 37: not ours
  rig.master_ep.deliver(can::make_frame(0x7E5, 8));  // LSS
  rig.master_ep.deliver(can::make_frame(0x080, 0));  // another SYNC producer
  rig.master_ep.deliver(can::make_frame(0x581, 8));  // an SDO answer nobody asked for
  can::Frame ext = can::make_frame(0, 8);
  ext.extended = true;
  ext.id = 0x18FF0001;
  rig.master_ep.deliver(ext);
  rig.cycle();
  EXPECT_EQ(rig.master->stats().unexpected, 5u);
  EXPECT_TRUE(rig.master->healthy()) << rig.master->reason();
}

TEST(MasterFaults, FollowingErrorAndNotFollowingBits) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  rig.drive(0).force_status_bits(0x2000, 0);
  rig.cycle();
  rig.cycle();
  EXPECT_TRUE(rig.proxy(0).health().following_error);
  EXPECT_TRUE(contains(rig.proxy(0).reason(), "following error"));
  rig.drive(0).force_status_bits(0, 0);
  rig.cycle();
  rig.cycle();
  EXPECT_TRUE(rig.proxy(0).healthy()) << rig.proxy(0).reason();
  rig.drive(1).force_status_bits(0, 0x1000);
  rig.cycle();
  rig.cycle();
  EXPECT_FALSE(rig.proxy(1).health().not_following);  // grace: 3 cycles
  rig.cycle();
  rig.cycle();
  EXPECT_TRUE(rig.proxy(1).health().not_following);
  EXPECT_TRUE(contains(rig.proxy(1).reason(), "bit 12"));
}

TEST(MasterFaults, RealFollowingErrorFromAJump) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  const double d = rig.proxy(0).feedback().position;
  // 5 cm in one cycle: the drive's demand gets there within its interpolation
  // period, the motor cannot, and the error grows beyond 0x6065 in a few cycles.
  int k = 0;
  for (; k < 10 && !rig.proxy(0).health().following_error; ++k) rig.cycle([&] { rig.proxy(0).set_position(d + 0.05); });
  EXPECT_TRUE(rig.proxy(0).health().following_error);
  EXPECT_LE(k, 4);
}

TEST(MasterFaults, BusOffErrorFrame) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  can::Frame e;
  e.error = true;
  e.id = 0x40;  // CAN_ERR_BUSOFF
  e.len = 8;
  rig.master_ep.deliver(e);
  rig.cycle();
  EXPECT_TRUE(rig.master->stats().bus.bus_off);
  EXPECT_FALSE(rig.master->healthy());
  EXPECT_EQ(std::string(rig.master->reason()), "CAN bus-off");
  e.id = 0x100;  // CAN_ERR_RESTARTED
  rig.master_ep.deliver(e);
  rig.cycle();
  EXPECT_TRUE(rig.master->healthy()) << rig.master->reason();
}

// A drive that reboots mid-run (the strict drive takes 1 s to boot): silent
// at once (no TPDO, then no heartbeat), then its boot-up names the reboot; a
// new bring-up (NMT reset, configuration) brings it back.
TEST(MasterFaults, DriveRebootWhileRunningIsNamedAndTheNextBringUpRecovers) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  rig.drive(1).power_on(rig.hub.now());
  int silent_at = -1, lost_at = -1, booted_at = -1;
  for (int k = 0; k < 1200 && booted_at < 0; ++k) {
    rig.cycle();
    const Health& h = rig.proxy(1).health();
    if (silent_at < 0 && h.pdo_timeout) silent_at = k;
    if (lost_at < 0 && h.heartbeat_lost) lost_at = k;
    if (booted_at < 0 && h.boot_up) booted_at = k;
  }
  EXPECT_GE(silent_at, 0);
  EXPECT_LE(silent_at, 4);  // bus.pdo_timeout_cycles
  EXPECT_GE(lost_at, 100);  // 150 ms consumer time
  EXPECT_LE(lost_at, 200);
  EXPECT_GE(booted_at, 990);  // 1 s boot time
  EXPECT_TRUE(rig.proxy(1).health().rebooted);
  EXPECT_FALSE(rig.master->healthy());
  EXPECT_TRUE(contains(rig.proxy(1).reason(), "node 2: no TPDO"));  // the first cause is kept
  EXPECT_TRUE(rig.proxy(0).healthy()) << rig.proxy(0).reason();
  // The drives the run left alone are disabled first, then the bus is left and brought up again.
  for (int i : {0, 2}) rig.proxy(i).request_disable_voltage();
  for (int k = 0; k < 5; ++k) rig.cycle();
  EXPECT_TRUE(rig.master->release().ok());
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  for (int k = 0; k < 50; ++k) rig.cycle();
  EXPECT_TRUE(rig.master->healthy()) << rig.master->reason();
}

// A drive that leaves operational by its NMT error behaviour (0x1029 = 0): here
// the SYNC stops for 10 ms (the controller stalled); the strict drive loses it
// after three periods, faults (0x6007 = 1) and goes pre-operational. Its
// heartbeat says so; the master names it; a new bring-up recovers.
TEST(MasterFaults, DriveGonePreOperationalIsNamedAndTheNextBringUpRecovers) {
  // Bring-up sends NMT reset communication (a homing reference survives it),
  // which leaves the drive's CiA 402 fault: the next bring-up resets it.
  auto cfg = rig_config(DriveMode::Csp);
  cfg.reset_faults = true;
  Rig rig(cfg);
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  for (int k = 0; k < 100; ++k) rig.cycle();
  ASSERT_TRUE(rig.master->healthy()) << rig.master->reason();
  for (int k = 0; k < 10; ++k) {  // a stall: no write(), so no SYNC (heartbeats are 50 ms apart)
    rig.hub.advance(1ms);
    rig.pump();
    for (auto& d : rig.drives) d->step_motor(1e-3);
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(rig.drive(i).nmt_state(), NmtState::PreOperational);
    EXPECT_EQ(rig.drive(i).state(), Cia402State::Fault);
  }
  for (int k = 0; k < 60; ++k) rig.cycle();  // up to the next heartbeat
  for (int i = 0; i < 3; ++i) {
    const Health& h = rig.proxy(i).health();
    EXPECT_TRUE(h.rebooted);
    EXPECT_FALSE(h.boot_up);
    EXPECT_EQ(rig.proxy(i).nmt_state(), NmtState::PreOperational);
  }
  EXPECT_FALSE(rig.master->healthy());
  // The SYNC-loss EMCY came first (the drives still sent EMCY): it names the cause.
  EXPECT_TRUE(contains(rig.master->reason(), "EMCY 0x8700")) << rig.master->reason();
  // No TPDO tells the state any more: the master asks by SDO (pre-operational answers).
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(rig.master->refresh_feedback(static_cast<std::size_t>(i)));
    EXPECT_EQ(rig.proxy(i).state(), Cia402State::Fault);
    EXPECT_EQ(rig.proxy(i).feedback().position_counts, rig.drive(i).position_counts());
  }
  rig.drive(2).set_silent(true);
  EXPECT_FALSE(rig.master->refresh_feedback(2));
  rig.drive(2).set_silent(false);
  EXPECT_TRUE(rig.master->release().ok());
  rig.bring_up();  // reset communication, then the fault reset, clear what the communication error left
  ASSERT_GE(rig.enable_all(), 0);
  for (int k = 0; k < 50; ++k) rig.cycle();
  EXPECT_TRUE(rig.master->healthy()) << rig.master->reason();
}

TEST(MasterFaults, ConfigurationErrorsNameTheField) {
  can::InProcBus hub;
  auto& ep = hub.endpoint("m");
  auto cfg = rig_config(DriveMode::Csp);
  cfg.axes[2].node_id = 1;
  try {
    Master m(ep, cfg);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "axis 2 (node 1): node id used twice"));
  }
  cfg = rig_config(DriveMode::Csp);
  cfg.axes[0].pulley_radius = 0;
  EXPECT_THROW(Master(ep, cfg), std::invalid_argument);
  cfg = rig_config(DriveMode::Csp);
  cfg.bus.bitrate = 500000;
  try {
    Master m(ep, cfg);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "865 bits per cycle worst case, 173 % of 500000 bit/s"));
  }
}

TEST(MasterFaults, HeartbeatTimeoutPerNode) {
  auto cfg = rig_config(DriveMode::Csp);
  cfg.axes[0].heartbeat_timeout = 0.4;
  Rig rig(cfg);
  rig.bring_up();
  for (int k = 0; k < 100; ++k) rig.cycle();
  rig.drive(0).set_heartbeat(false);
  rig.drive(2).set_heartbeat(false);
  int lost0 = -1, lost2 = -1;
  for (int k = 0; k < 600; ++k) {
    rig.cycle();
    if (lost0 < 0 && rig.proxy(0).health().heartbeat_lost) lost0 = k;
    if (lost2 < 0 && rig.proxy(2).health().heartbeat_lost) lost2 = k;
  }
  EXPECT_GE(lost2, 100);
  EXPECT_LE(lost2, 160);
  EXPECT_GE(lost0, 350);
  EXPECT_LE(lost0, 410);
}

TEST(MasterFaults, FaultResetRequestedDuringTheFaultReactionWaitsForFault) {
  Rig rig(rig_config(DriveMode::Cst));
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  for (int k = 0; k < 50; ++k) rig.cycle([&] { rig.proxy(0).set_torque(2.0); });
  rig.drive(0).inject_fault(0x3210);
  rig.cycle();
  rig.cycle();
  ASSERT_EQ(rig.proxy(0).state(), Cia402State::FaultReactionActive);  // still braking
  rig.proxy(0).request_fault_reset();
  int k = 0;
  for (; k < 200 && !rig.proxy(0).healthy(); ++k) rig.cycle();
  EXPECT_LT(k, 200) << rig.proxy(0).reason();
  EXPECT_FALSE(rig.proxy(0).health().reset_failed);
  EXPECT_EQ(rig.proxy(0).state(), Cia402State::SwitchOnDisabled);
}

// The controller dies: no more write(), so no SYNC, RPDO or heartbeat. Every
// drive notices (SYNC loss after three periods, the master's heartbeat after
// its consumer time), faults and goes pre-operational (0x1029 = 0). A master
// that comes back sees it in the heartbeats and the EMCYs; only a new
// bring-up (NMT reset) brings them back, with reset_faults if a fault stays.
TEST(MasterFaults, DrivesFaultWhenTheMasterGoesSilent) {
  auto cfg = rig_config(DriveMode::Csp);
  cfg.reset_faults = true;  // reset communication leaves the fault: the next bring-up resets it
  Rig rig(cfg);
  rig.bring_up();
  std::uint32_t v = 0;
  ASSERT_EQ(rig.drive(0).read(0x1016, 1, v), 0u);
  EXPECT_EQ(v, 127u << 16 | 150u);
  ASSERT_GE(rig.enable_all(), 0);
  for (int k = 0; k < 300; ++k) rig.cycle();  // the master's SYNC and heartbeat keep them happy
  for (int i = 0; i < 3; ++i) ASSERT_EQ(rig.drive(i).state(), Cia402State::OperationEnabled);
  for (int k = 0; k < 250; ++k) {
    rig.hub.advance(1ms);
    rig.pump();
    for (auto& d : rig.drives) d->step_motor(1e-3);
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(rig.drive(i).state(), Cia402State::Fault) << "drive " << i;
    EXPECT_EQ(rig.drive(i).nmt_state(), NmtState::PreOperational) << "drive " << i;
  }
  for (int k = 0; k < 60; ++k) rig.cycle();
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(rig.proxy(i).health().rebooted);  // left operational
    EXPECT_TRUE(rig.proxy(i).health().emcy);
  }
  std::array<bool, 3> sync_lost{};  // the first error each drive saw: SYNC lost after 3 ms
  for (const EmcyRecord& r : rig.master->emcy_log())
    if (r.emcy.code == 0x8700 && r.stops) sync_lost[static_cast<std::size_t>(r.node - 1)] = true;
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(sync_lost[static_cast<std::size_t>(i)]) << "node " << i + 1;
  EXPECT_TRUE(rig.master->release().ok());
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  for (int k = 0; k < 20; ++k) rig.cycle();
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(rig.proxy(i).healthy()) << rig.proxy(i).reason();
}
