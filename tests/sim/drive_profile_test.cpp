// The drive profiles: strict() has every rule of a commercial servo with its
// timing, lenient() none of the timing-dependent ones (issue 14 deliverable 2).
#include "drive_bench.hpp"

#include <cmath>

#include "lindelta/canopen/sdo_abort.hpp"

using namespace lindelta;
using namespace lindelta::canopen;
using namespace std::chrono_literals;
using lindelta::test::DriveBench;
namespace ac = lindelta::canopen::abort_code;

namespace {

sim::DriveProfile strict() { return sim::DriveProfile::strict(); }
sim::DriveProfile lenient() { return sim::DriveProfile::lenient(); }

can::Frame upload(std::uint16_t index, std::uint8_t sub) {
  return can::make_frame(0x600 + DriveBench::kNode, 8,
                         {0x40, static_cast<std::uint8_t>(index), static_cast<std::uint8_t>(index >> 8), sub});
}

}  // namespace

TEST(SimDriveProfile, Named) {
  sim::DriveProfile p;
  EXPECT_TRUE(sim::DriveProfile::named("lenient", p));
  EXPECT_EQ(p.boot_time, lenient().boot_time);
  EXPECT_TRUE(sim::DriveProfile::named("strict", p));
  EXPECT_EQ(p.boot_time, strict().boot_time);
  EXPECT_FALSE(sim::DriveProfile::named("typical", p));
}

TEST(SimDriveProfile, BootTimeAndSdoLatency) {
  for (const auto& prof : {strict(), lenient()}) {
    DriveBench b(prof);
    EXPECT_NEAR(b.hub.now().count() * 1e-9, prof.boot_time, 1.5e-3);
    b.m.send(upload(0x1000, 0));
    int waited = 0;
    for (; waited < 100; ++waited) {
      b.step();
      if (DriveBench::count(b.take(), 0x587)) break;
    }
    EXPECT_EQ(waited, static_cast<int>(std::lround(prof.sdo_latency * 1e3))) << "ms until the answer";
  }
}

TEST(SimDriveProfile, ModeSwitchLatencyAndRefusalWhileEnabled) {
  DriveBench b(strict());
  b.setup(mode_csp);
  EXPECT_EQ(b.d.write(0x6060, 0, mode_cst), ac::device_state);  // refused in Operation enabled
  EXPECT_EQ(b.d.write(0x6060, 0, mode_csp), 0u);                // the same mode is no switch
  ASSERT_EQ(b.d.write(0x6040, 0, 0x06), 0u);
  ASSERT_EQ(b.d.write(0x6060, 0, mode_cst), 0u);
  EXPECT_EQ(b.read(0x6060, 0), static_cast<std::uint32_t>(mode_cst));
  int ms = 0;
  for (; ms < 100 && b.d.mode() != mode_cst; ++ms) b.step();
  EXPECT_EQ(ms, 20);  // 0x6061 follows 20 ms later

  DriveBench l(lenient());
  l.setup(mode_csp);
  EXPECT_EQ(l.d.write(0x6060, 0, mode_cst), 0u);
  EXPECT_EQ(l.d.mode(), mode_cst);  // at once
}

// A CSP target the motor cannot follow (torque limited to 0.1 %): beyond
// 0x6065 the statusword shows bit 13; strict faults after 0x6066 with EMCY 0x8611.
TEST(SimDriveProfile, FollowingErrorFaultsAfterItsTime) {
  for (const auto& prof : {strict(), lenient()}) {
    DriveBench b(prof);
    b.setup(mode_csp);
    ASSERT_EQ(b.d.write(0x6072, 0, 1), 0u);
    ASSERT_EQ(b.d.write(0x6065, 0, 100), 0u);
    ASSERT_EQ(b.d.write(0x6066, 0, 10), 0u);
    int ms = 0;
    for (; ms < 100 && b.d.state() == Cia402State::OperationEnabled; ++ms) {
      b.cycle(1000);
      if (ms == 3) {
        EXPECT_NE(b.d.last_sync().statusword & sw::following_error, 0);
      }
    }
    const auto e = DriveBench::emcys(b.take());
    if (prof.following_error_fault) {
      EXPECT_EQ(b.d.state() == Cia402State::FaultReactionActive || b.d.state() == Cia402State::Fault, true);
      EXPECT_NEAR(ms, 11, 1);  // over the window from the first SYNC on, 10 ms
      ASSERT_EQ(e.size(), 1u);
      EXPECT_EQ(e[0].code, 0x8611);
      EXPECT_EQ(e[0].register_, 0x21);  // generic + device profile
    } else {
      EXPECT_EQ(b.d.state(), Cia402State::OperationEnabled);
      EXPECT_TRUE(e.empty());
    }
  }
}

// SYNC stops while operational: strict loses it after three periods (EMCY
// 0x8700, 0x6007 = 1: fault, 0x1029 = 0: pre-operational).
TEST(SimDriveProfile, SyncLossIsACommunicationError) {
  for (const auto& prof : {strict(), lenient()}) {
    DriveBench b(prof);
    b.setup(mode_csp);
    for (int k = 0; k < 20; ++k) b.cycle();
    b.run(10);  // no SYNC
    const auto e = DriveBench::emcys(b.take());
    if (prof.sync_loss) {
      ASSERT_EQ(e.size(), 1u);
      EXPECT_EQ(e[0].code, 0x8700);
      EXPECT_EQ(b.d.state(), Cia402State::Fault);
      EXPECT_EQ(b.d.nmt_state(), NmtState::PreOperational);
    } else {
      EXPECT_TRUE(e.empty());
      EXPECT_EQ(b.d.state(), Cia402State::OperationEnabled);
      EXPECT_EQ(b.d.nmt_state(), NmtState::Operational);
    }
  }
}

// 0x6007 = 3: a lost heartbeat quick-stops the drive (no fault) and, by
// 0x1029 = 0, leaves it pre-operational; the EMCY remains a warning.
TEST(SimDriveProfile, AbortConnectionQuickStop) {
  DriveBench b(strict());
  ASSERT_EQ(b.d.write(0x6007, 0, 3), 0u);
  b.setup(mode_csp);
  ASSERT_EQ(b.d.write(0x1016, 1, 0x7Eu << 16 | 30), 0u);
  for (int k = 0; k < 50; ++k) {
    if (k % 10 == 0) b.m.send(can::make_frame(0x77E, 1, {0x05}));
    b.cycle();
  }
  b.take();
  for (int k = 0; k < 40; ++k) b.step(true);  // the master's SYNC goes on, its heartbeat does not
  const auto e = DriveBench::emcys(b.take());
  ASSERT_GE(e.size(), 1u);
  EXPECT_EQ(e[0].code, 0x8130);
  EXPECT_EQ(b.d.nmt_state(), NmtState::PreOperational);
  EXPECT_EQ(b.d.state(), Cia402State::SwitchOnDisabled);  // quick stop at rest, then option 2
  EXPECT_NE(b.d.statusword() & sw::warning, 0);
}

// Leaving Operational (NMT enter pre-operational) while driving the motor:
// strict treats it as an abort connection (EMCY 0x8100, fault); lenient
// keeps the drive enabled.
TEST(SimDriveProfile, LeavingOperationalWhileEnabled) {
  for (const auto& prof : {strict(), lenient()}) {
    DriveBench b(prof);
    b.setup(mode_csp);
    for (int k = 0; k < 5; ++k) b.cycle();
    b.take();
    b.nmt(NmtCommand::EnterPreOperational);
    const auto e = DriveBench::emcys(b.take());
    EXPECT_EQ(b.d.nmt_state(), NmtState::PreOperational);
    if (prof.leave_operational) {
      ASSERT_EQ(e.size(), 1u);
      EXPECT_EQ(e[0].code, 0x8100);
      EXPECT_NE(b.d.state(), Cia402State::OperationEnabled);
    } else {
      EXPECT_TRUE(e.empty());
      EXPECT_EQ(b.d.state(), Cia402State::OperationEnabled);
    }
  }
}

// SYNC every 2 ms against 0x60C2 = 1 ms: strict faults (EMCY 0x6320) after
// five periods in a row.
TEST(SimDriveProfile, SyncPeriodDisagreeingWithInterpolationPeriod) {
  for (const auto& prof : {strict(), lenient()}) {
    DriveBench b(prof);
    b.setup(mode_csp);
    for (int k = 0; k < 30; ++k) {
      b.cycle();
      b.step();  // no SYNC this millisecond
    }
    const auto e = DriveBench::emcys(b.take());
    if (prof.sync_mismatch_fault) {
      ASSERT_EQ(e.size(), 1u);
      EXPECT_EQ(e[0].code, 0x6320);
      EXPECT_NE(b.d.state(), Cia402State::OperationEnabled);
    } else {
      EXPECT_TRUE(e.empty());
      EXPECT_EQ(b.d.state(), Cia402State::OperationEnabled);
    }
  }
}

// Loss of the power stage supply: fault 0x3220 (generic + voltage), bit 4
// clear; no fault reset until it is back.
TEST(SimDriveProfile, PowerStageLoss) {
  DriveBench b(strict());
  b.setup(mode_csp);
  b.d.set_power_stage(false);
  auto e = DriveBench::emcys(b.take());
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].code, 0x3220);
  EXPECT_EQ(e[0].register_, 0x05);
  b.run(5);
  EXPECT_EQ(b.d.state(), Cia402State::Fault);
  EXPECT_EQ(b.d.statusword() & sw::voltage_enabled, 0);
  EXPECT_TRUE(b.d.brake_engaged() || b.d.applied_torque() == 0.0);
  ASSERT_EQ(b.d.write(0x6040, 0, 0x00), 0u);
  ASSERT_EQ(b.d.write(0x6040, 0, 0x80), 0u);
  EXPECT_EQ(b.d.state(), Cia402State::Fault);
  b.d.set_power_stage(true);
  ASSERT_EQ(b.d.write(0x6040, 0, 0x00), 0u);
  ASSERT_EQ(b.d.write(0x6040, 0, 0x80), 0u);
  EXPECT_EQ(b.d.state(), Cia402State::SwitchOnDisabled);
  EXPECT_NE(b.d.statusword() & sw::voltage_enabled, 0);
}

// A reboot mid-run: silent for the boot time, then a boot-up message, the
// dictionary at its defaults, pre-operational, switch on disabled.
TEST(SimDriveProfile, RebootMidRun) {
  DriveBench b(strict());
  b.setup(mode_csp);
  for (int k = 0; k < 5; ++k) b.cycle();
  b.take();
  b.d.reboot(b.hub.now());
  int ms = 0;
  std::vector<can::Frame> f;
  for (; ms < 2000; ++ms) {
    b.cycle();
    f = b.take();
    if (DriveBench::count(f, 0x707)) break;
    ASSERT_TRUE(f.empty()) << "silent while booting";
  }
  EXPECT_NEAR(ms, 1000, 1);
  EXPECT_EQ(f[0].len, 1);
  EXPECT_EQ(f[0].data[0], 0x00);
  EXPECT_EQ(b.d.nmt_state(), NmtState::PreOperational);
  EXPECT_EQ(b.d.state(), Cia402State::SwitchOnDisabled);
  EXPECT_EQ(b.read(0x6060, 0), 0u);
  EXPECT_EQ(b.read(0x1400, 1), 0x207u);  // the factory mapping again: RPDO1 is the controlword only
  EXPECT_EQ(b.read(0x1600, 0), 1u);
}

// Strict's holding brake closes 50 ms after a disable at standstill; the
// drive holds the motor until then.
TEST(SimDriveProfile, BrakeEngageDelay) {
  DriveBench b(strict());
  b.setup(mode_csp);
  for (int k = 0; k < 5; ++k) b.cycle();
  ASSERT_EQ(b.d.write(0x6040, 0, 0x06), 0u);
  int ms = 0;
  for (; ms < 200 && !b.d.brake_engaged(); ++ms) b.step(true);
  EXPECT_NEAR(ms, 50, 1);
}
