// The master against three simulated drives on the in-process bus: bring-up,
// enabling, CSP and CST cycles with every RPDO / SYNC / TPDO checked.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "lindelta/canopen/pdo.hpp"
#include "rig.hpp"

using namespace lindelta;
using namespace lindelta::canopen;
using lindelta::test::Rig;
using lindelta::test::rig_config;

TEST(Master, ConfiguresPdosTheCia301Way) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  for (int i = 0; i < 3; ++i) {
    auto& d = rig.drive(i);
    const std::uint32_t n = static_cast<std::uint32_t>(i + 1);
    std::uint32_t v = 0;
    ASSERT_EQ(d.read(0x1400, 1, v), 0u);
    EXPECT_EQ(v, 0x200 + n);
    ASSERT_EQ(d.read(0x1400, 2, v), 0u);
    EXPECT_EQ(v, 1u);
    ASSERT_EQ(d.read(0x1600, 0, v), 0u);
    EXPECT_EQ(v, 3u);
    ASSERT_EQ(d.read(0x1600, 2, v), 0u);
    EXPECT_EQ(v, 0x607A0020u);
    ASSERT_EQ(d.read(0x1A00, 3, v), 0u);
    EXPECT_EQ(v, 0x60770010u);
    ASSERT_EQ(d.read(0x1801, 1, v), 0u);  // the drive's default TPDO2 is switched off
    EXPECT_TRUE(v & 0x80000000u);
    ASSERT_EQ(d.read(0x1401, 1, v), 0u);
    EXPECT_TRUE(v & 0x80000000u);
    ASSERT_EQ(d.read(0x60C2, 1, v), 0u);
    EXPECT_EQ(v, 1u);
    ASSERT_EQ(d.read(0x60C2, 2, v), 0u);
    EXPECT_EQ(static_cast<std::int8_t>(v), -3);
    ASSERT_EQ(d.read(0x1017, 0, v), 0u);
    EXPECT_EQ(v, 50u);
    ASSERT_EQ(d.read(0x1006, 0, v), 0u);
    EXPECT_EQ(v, 1000u);
    ASSERT_EQ(d.read(0x6072, 0, v), 0u);
    EXPECT_EQ(v, 2362u);  // 3.0 / 1.27 N·m in per mille
    EXPECT_EQ(d.mode(), 8);
    EXPECT_EQ(d.nmt_state(), NmtState::Operational);
    EXPECT_EQ(rig.proxy(i).scaling().rated_torque, 1.27);
  }
  EXPECT_TRUE(rig.master->running());
  EXPECT_EQ(rig.master->budget().bits_worst, 865);
}

TEST(Master, EnablesInThreeCyclesWithoutAJump) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  // Give the axes non-zero positions before enabling.
  for (int i = 0; i < 3; ++i) rig.drive(i).set_feedback(0.3 * (i + 1), 0, 0);
  rig.cycle();
  rig.cycle();
  const int n = rig.enable_all();
  EXPECT_GE(n, 3);
  EXPECT_LE(n, 4);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(rig.drive(i).state(), Cia402State::OperationEnabled);
    EXPECT_EQ(rig.drive(i).last_sync().target_position, rig.drive(i).position_counts()) << "axis " << i;
    EXPECT_NEAR(rig.drive(i).angle(), 0.3 * (i + 1), 1e-4);
    EXPECT_TRUE(rig.proxy(i).healthy()) << rig.proxy(i).reason();
  }
}

namespace {

// Checks one cycle's frames as the sniffer saw them: three RPDOs, then SYNC, then
// three TPDOs, each RPDO equal to what the proxy says it sent.
void expect_cycle_frames(Rig& rig, int cycle) {
  can::Frame f;
  int rpdos = 0, tpdos = 0;
  bool sync = false;
  while (rig.sniffer.poll(f) == can::RecvStatus::Ok) {
    const CobInfo c = classify(f.id);
    if (c.function == Function::Heartbeat) continue;
    if (c.function == Function::Rpdo1) {
      ASSERT_FALSE(sync) << "RPDO after SYNC in cycle " << cycle;
      const auto& p = rig.proxy(c.node - 1);
      EXPECT_EQ(get_le(&f.data[0], 2), p.controlword());
      if (p.mode() == DriveMode::Csp) {
        ASSERT_EQ(f.len, 8);
        EXPECT_EQ(static_cast<std::int32_t>(get_le(&f.data[2], 4)), p.target_counts());
        EXPECT_EQ(static_cast<std::int16_t>(get_le(&f.data[6], 2)), p.torque_permille());
      } else {
        ASSERT_EQ(f.len, 4);
        EXPECT_EQ(static_cast<std::int16_t>(get_le(&f.data[2], 2)), p.torque_permille());
      }
      ++rpdos;
    } else if (c.function == Function::Sync) {
      EXPECT_EQ(rpdos, 3) << "cycle " << cycle;
      sync = true;
    } else if (c.function == Function::Tpdo1) {
      ASSERT_TRUE(sync) << "TPDO before SYNC in cycle " << cycle;
      ASSERT_EQ(f.len, 8);
      const auto& s = rig.drive(c.node - 1).last_sync();
      EXPECT_EQ(get_le(&f.data[0], 2), s.statusword);
      EXPECT_EQ(static_cast<std::int32_t>(get_le(&f.data[2], 4)), s.position);
      ++tpdos;
    } else {
      ADD_FAILURE() << "unexpected frame 0x" << std::hex << f.id << " in cycle " << std::dec << cycle;
    }
  }
  EXPECT_TRUE(sync) << "cycle " << cycle;
  EXPECT_EQ(tpdos, 3) << "cycle " << cycle;
}

}  // namespace

TEST(Master, CspThousandCyclesEveryFrameCheckedAndTracking) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  rig.drain_sniffer();
  double start[3];
  for (int i = 0; i < 3; ++i) start[i] = rig.proxy(i).feedback().position;
  double worst = 0;
  for (int k = 0; k < 1000; ++k) {
    const double t = k * 1e-3;
    rig.cycle([&] {
      for (int i = 0; i < 3; ++i) {
        auto& p = rig.proxy(i);
        ASSERT_TRUE(p.feedback().fresh) << "cycle " << k;
        // The master's feedback is exactly what the drive sent at the previous SYNC.
        EXPECT_EQ(p.feedback().position_counts, rig.drive(i).last_sync().position);
        if (k > 20) worst = std::max(worst, std::fabs(p.feedback().position - (start[i] + 0.005 * std::sin(2 * std::numbers::pi * (t - 2e-3)))));
        ASSERT_TRUE(p.set_position(start[i] + 0.005 * std::sin(2 * std::numbers::pi * t), 0.01));
      }
    });
    expect_cycle_frames(rig, k);
    for (int i = 0; i < 3; ++i) {
      // The drive latched at this SYNC what the master sent in this cycle.
      const auto& s = rig.drive(i).last_sync();
      EXPECT_TRUE(s.rpdo_fresh);
      EXPECT_EQ(s.controlword, 0x0F);
      EXPECT_EQ(s.target_position, rig.proxy(i).target_counts());
      EXPECT_EQ(s.torque_offset, rig.proxy(i).scaling().to_permille(0.01));
    }
  }
  // The drives' own loops track a 5 mm, 1 Hz sine to a fraction of a millimetre (2 cycles late).
  EXPECT_LT(worst, 2e-4);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(rig.proxy(i).healthy()) << rig.proxy(i).reason();
  EXPECT_EQ(rig.master->stats().unexpected, 0u);
  EXPECT_EQ(rig.master->stats().malformed, 0u);
  EXPECT_EQ(rig.master->stats().cycles, 1000u + 4u);
}

TEST(Master, CstAppliesTheTorqueAndReportsIt) {
  Rig rig(rig_config(DriveMode::Cst));
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  rig.drain_sniffer();
  for (int k = 0; k < 1000; ++k) {
    const double tau = 0.2 * std::sin(2 * std::numbers::pi * 2 * k * 1e-3);
    rig.cycle([&] {
      for (int i = 0; i < 3; ++i) ASSERT_TRUE(rig.proxy(i).set_torque(tau));
    });
    expect_cycle_frames(rig, k);
    for (int i = 0; i < 3; ++i) {
      const auto& p = rig.proxy(i);
      EXPECT_EQ(rig.drive(i).last_sync().target_torque, p.scaling().to_permille(tau));
      // The drive applies what it was told, in its own sign convention.
      EXPECT_NEAR(rig.drive(i).applied_torque(), p.scaling().polarity * tau, 1.27e-3);
    }
  }
  rig.cycle();
  for (int i = 0; i < 3; ++i) {
    const auto& p = rig.proxy(i);
    // Torque actual comes back in N·m in the slider's sign; the drive samples it at
    // SYNC 999, before applying that SYNC's target: the torque of cycle 998.
    const double last = 0.2 * std::sin(2 * std::numbers::pi * 2 * 998e-3);
    EXPECT_NEAR(p.feedback().torque, last, 1.27e-3);
    EXPECT_TRUE(p.healthy()) << p.reason();
  }
}

TEST(Master, TorqueIsClampedToTheAxisMaximum) {
  Rig rig(rig_config(DriveMode::Cst));
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  rig.cycle([&] { ASSERT_TRUE(rig.proxy(0).set_torque(50.0)); });
  EXPECT_EQ(rig.proxy(0).torque_permille(), rig.proxy(0).scaling().to_permille(3.0));
  EXPECT_FALSE(rig.proxy(0).set_torque(std::nan("")));
  EXPECT_FALSE(rig.proxy(0).set_position(0.1));  // wrong mode
}

// Quick stop option code 6 (the default): brake on the quick stop ramp and stay
// in Quick stop active, holding, until the master switches the power off.
TEST(Master, QuickStopBrakesAndHoldsInQuickStopActive) {
  Rig rig(rig_config(DriveMode::Cst));
  rig.bring_up();
  std::uint32_t v = 0;
  ASSERT_EQ(rig.drive(0).read(0x605A, 0, v), 0u);
  EXPECT_EQ(v, 6u);  // written at bring-up
  ASSERT_GE(rig.enable_all(), 0);
  for (int k = 0; k < 50; ++k) rig.cycle([&] { rig.proxy(0).set_torque(1.0); });
  ASSERT_GT(std::fabs(rig.drive(0).velocity()), 10.0);
  rig.proxy(0).request_quick_stop();
  rig.cycle();
  rig.cycle();
  EXPECT_EQ(rig.drive(0).state(), Cia402State::QuickStopActive);
  EXPECT_LT(rig.drive(0).applied_torque() * rig.drive(0).velocity(), 0);  // braking
  for (int k = 0; k < 200; ++k) rig.cycle();
  EXPECT_EQ(rig.drive(0).state(), Cia402State::QuickStopActive);
  EXPECT_EQ(rig.proxy(0).state(), Cia402State::QuickStopActive);
  EXPECT_LT(std::fabs(rig.drive(0).velocity()), 1e-2);
  rig.proxy(0).request_disable_voltage();
  rig.cycle();
  rig.cycle();
  rig.cycle();
  EXPECT_EQ(rig.proxy(0).state(), Cia402State::SwitchOnDisabled);
}

// Option code 2: the drive ends in Switch on disabled by itself.
TEST(Master, QuickStopOptionTwoEndsInSwitchOnDisabled) {
  auto cfg = rig_config(DriveMode::Cst);
  cfg.quick_stop.option_code = 2;
  Rig rig(cfg);
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  for (int k = 0; k < 50; ++k) rig.cycle([&] { rig.proxy(0).set_torque(1.0); });
  rig.proxy(0).request_quick_stop();
  for (int k = 0; k < 200 && rig.drive(0).state() != Cia402State::SwitchOnDisabled; ++k) rig.cycle();
  EXPECT_EQ(rig.drive(0).state(), Cia402State::SwitchOnDisabled);
  EXPECT_LT(std::fabs(rig.drive(0).velocity()), 1e-2);
  rig.cycle();  // the next SYNC's TPDO carries the new state ...
  rig.cycle();  // ... and the next read() decodes it
  EXPECT_EQ(rig.proxy(0).state(), Cia402State::SwitchOnDisabled);
}

TEST(Master, DisableGoesToReadyToSwitchOn) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  rig.proxy(2).request_disable();
  rig.cycle();
  rig.cycle();
  EXPECT_EQ(rig.drive(2).state(), Cia402State::ReadyToSwitchOn);
  EXPECT_EQ(rig.proxy(2).state(), Cia402State::ReadyToSwitchOn);
  EXPECT_EQ(rig.drive(0).state(), Cia402State::OperationEnabled);
}

TEST(Master, VelocityTpdoWhenTheBudgetAllows) {
  auto cfg = rig_config(DriveMode::Cst);
  cfg.velocity_pdo = true;
  cfg.cycle_rate = 500;
  Rig rig(cfg);
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  for (int k = 0; k < 100; ++k) rig.cycle([&] { rig.proxy(0).set_torque(0.5); });
  rig.cycle();
  const auto& p = rig.proxy(0);
  const double v = p.scaling().to_metres_per_s(static_cast<std::int32_t>(rig.drive(0).velocity() / (2 * std::numbers::pi) * 131072));
  EXPECT_GT(std::fabs(p.feedback().velocity), 0.1);
  EXPECT_NEAR(p.feedback().velocity, v, 0.05 * std::fabs(v));
  cfg.cycle_rate = 1000;
  EXPECT_THROW(Rig bad(cfg), std::invalid_argument);
}

TEST(Master, VelocityEstimatedFromPositionsOtherwise) {
  Rig rig(rig_config(DriveMode::Cst));
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  for (int k = 0; k < 100; ++k) rig.cycle([&] { rig.proxy(0).set_torque(0.5); });
  const double v_motor = rig.drive(0).velocity();  // rad/s at the last SYNC ~ mid-interval of the estimate
  const double v = v_motor * 0.02;                 // slider m/s (polarity +1 on axis 0)
  EXPECT_NEAR(rig.proxy(0).feedback().velocity, v, 0.03 * std::fabs(v));
}
