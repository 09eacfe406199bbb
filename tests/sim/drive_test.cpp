// The simulated drive on its own: object dictionary rules, PDO mapping checks,
// and the CSP / CST behaviour of its motor model.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "lindelta/can/inproc_bus.hpp"
#include "lindelta/canopen/pdo.hpp"
#include "lindelta/canopen/sdo_abort.hpp"
#include "lindelta/sim/drive.hpp"

using namespace lindelta;
using namespace lindelta::canopen;
using namespace std::chrono_literals;
namespace ac = lindelta::canopen::abort_code;

namespace {

struct Bench {
  can::InProcBus hub;
  can::InProcEndpoint& m = hub.endpoint("master");
  can::InProcEndpoint& e = hub.endpoint("drive");
  sim::SimDrive d{e, params()};
  static sim::DriveParams params() {
    sim::DriveParams p;
    p.node = 7;
    p.profile = sim::DriveProfile::lenient();  // instant: these tests are about other things
    return p;
  }
  Bench() {
    d.power_on(hub.now());
    hub.advance(30ms);
    d.tick(hub.now());
  }
  // Maps RPDO1 / TPDO1 like the master does and starts the node.
  void setup(std::int8_t mode) {
    const PdoMapping rp = default_rpdo(mode == mode_csp ? DriveMode::Csp : DriveMode::Cst), tp = default_tpdo();
    ASSERT_EQ(d.write(0x1400, 1, 0x80000207), 0u);
    ASSERT_EQ(d.write(0x1400, 2, 1), 0u);
    ASSERT_EQ(d.write(0x1600, 0, 0), 0u);
    for (int i = 0; i < rp.count; ++i) ASSERT_EQ(d.write(0x1600, static_cast<std::uint8_t>(i + 1), rp.entry[i].encoded()), 0u);
    ASSERT_EQ(d.write(0x1600, 0, rp.count), 0u);
    ASSERT_EQ(d.write(0x1400, 1, 0x207), 0u);
    ASSERT_EQ(d.write(0x1800, 1, 0x80000187), 0u);
    ASSERT_EQ(d.write(0x1800, 2, 1), 0u);
    ASSERT_EQ(d.write(0x1A00, 0, 0), 0u);
    for (int i = 0; i < tp.count; ++i) ASSERT_EQ(d.write(0x1A00, static_cast<std::uint8_t>(i + 1), tp.entry[i].encoded()), 0u);
    ASSERT_EQ(d.write(0x1A00, 0, tp.count), 0u);
    ASSERT_EQ(d.write(0x1800, 1, 0x187), 0u);
    ASSERT_EQ(d.write(0x1801, 1, 0x80000287), 0u);
    ASSERT_EQ(d.write(0x6060, 0, static_cast<std::uint8_t>(mode)), 0u);
    m.send(can::make_frame(0, 2, {1, 7}));
    d.process(hub.now());
    ASSERT_EQ(d.nmt_state(), NmtState::Operational);
    for (std::uint16_t c : {0x06, 0x07, 0x0F}) ASSERT_EQ(d.write(0x6040, 0, c), 0u);
    ASSERT_EQ(d.state(), Cia402State::OperationEnabled);
  }
  // One 1 ms cycle: RPDO (controlword 0x0F + payload), SYNC, motor step.
  void cycle(std::int32_t target, std::int16_t torque) {
    can::Frame r = can::make_frame(0x207, 8);
    put_le(&r.data[0], 0x0F, 2);
    if (d.mode() == mode_csp) {
      put_le(&r.data[2], static_cast<std::uint32_t>(target), 4);
      put_le(&r.data[6], static_cast<std::uint16_t>(torque), 2);
    } else {
      r.len = 4;
      put_le(&r.data[2], static_cast<std::uint16_t>(torque), 2);
    }
    m.send(r);
    m.send(can::make_frame(0x080, 0));
    d.process(hub.now());
    d.step_motor(1e-3);
    hub.advance(1ms);
    can::Frame f;
    while (m.poll(f) == can::RecvStatus::Ok) {}
  }
};

}  // namespace

TEST(SimDrive, BootsWithABootUpMessage) {
  can::InProcBus hub;
  auto& m = hub.endpoint("m");
  auto& e = hub.endpoint("d");
  sim::DriveParams p;
  p.node = 9;
  p.profile = sim::DriveProfile::lenient();  // boots in 20 ms
  sim::SimDrive d(e, p);
  d.power_on(hub.now());
  d.tick(hub.now() + 19ms);
  can::Frame f;
  EXPECT_EQ(m.poll(f), can::RecvStatus::Timeout);
  d.tick(hub.now() + 20ms);
  ASSERT_EQ(m.poll(f), can::RecvStatus::Ok);
  EXPECT_EQ(f.id, 0x709u);
  EXPECT_EQ(f.len, 1);
  EXPECT_EQ(f.data[0], 0x00);
  EXPECT_EQ(d.nmt_state(), NmtState::PreOperational);
  EXPECT_EQ(d.state(), Cia402State::SwitchOnDisabled);
}

TEST(SimDrive, ObjectDictionaryRules) {
  Bench b;
  std::uint32_t v = 0;
  EXPECT_EQ(b.d.read(0x1000, 0, v), 0u);
  EXPECT_EQ(v & 0xFFFF, 402u);
  EXPECT_EQ(b.d.read(0x6076, 0, v), 0u);
  EXPECT_EQ(v, 1270u);
  EXPECT_EQ(b.d.write(0x6076, 0, 0), ac::value_too_low);  // rw, as CiA 402 declares it
  EXPECT_EQ(b.d.write(0x6076, 0, 1270), 0u);
  EXPECT_EQ(b.d.write(0x6041, 0, 5), ac::read_only);
  EXPECT_EQ(b.d.read(0x6099, 0, v), 0u);  // homing speeds: two sub-indices
  EXPECT_EQ(v, 2u);
  EXPECT_EQ(b.d.read(0x60FF, 0, v), ac::no_object);
  EXPECT_EQ(b.d.write(0x6098, 0, 36), ac::bad_value);  // no method lindelta does not know
  EXPECT_EQ(b.d.write(0x6098, 0, 0xFE), 0u);           // -2: hard stop
  EXPECT_EQ(b.d.read(0x1600, 9, v), ac::no_subindex);
  // 0x6502 advertises only the modes the drive moves in (issue 14 item 6).
  EXPECT_EQ(b.d.read(0x6502, 0, v), 0u);
  EXPECT_EQ(v, supported_mode_bit(mode_homing) | supported_mode_bit(mode_csp) | supported_mode_bit(mode_cst));
  EXPECT_EQ(b.d.write(0x6060, 0, 6), 0u);
  for (std::uint32_t m : {1, 3, 4, 9}) EXPECT_EQ(b.d.write(0x6060, 0, m), ac::bad_value) << "mode " << m;
  EXPECT_EQ(b.d.write(0x6060, 0, 10), 0u);
  EXPECT_EQ(b.d.write(0x6060, 0, 8), 0u);
}

TEST(SimDrive, PdoMappingChecks) {
  Bench b;
  // Mapping changes only with the PDO invalid and the count zero.
  EXPECT_EQ(b.d.write(0x1600, 0, 0), ac::unsupported_access);
  ASSERT_EQ(b.d.write(0x1400, 1, 0x80000207), 0u);
  EXPECT_EQ(b.d.write(0x1600, 1, 0x60400010), ac::unsupported_access);  // count still 1
  ASSERT_EQ(b.d.write(0x1600, 0, 0), 0u);
  ASSERT_EQ(b.d.write(0x1600, 1, 0x607A0020), 0u);
  ASSERT_EQ(b.d.write(0x1600, 2, 0x607A0020), 0u);
  ASSERT_EQ(b.d.write(0x1600, 3, 0x60400010), 0u);
  EXPECT_EQ(b.d.write(0x1600, 0, 3), ac::pdo_too_long);  // 80 bits
  ASSERT_EQ(b.d.write(0x1600, 1, 0x60410010), 0u);       // statusword is read-only: not RPDO-mappable
  EXPECT_EQ(b.d.write(0x1600, 0, 1), ac::not_mappable);
  ASSERT_EQ(b.d.write(0x1600, 1, 0x607A0010), 0u);  // wrong length
  EXPECT_EQ(b.d.write(0x1600, 0, 1), ac::not_mappable);
  std::uint32_t v = 9;
  ASSERT_EQ(b.d.read(0x1600, 0, v), 0u);
  EXPECT_EQ(v, 0u);  // refused counts are not kept
  // A valid COB-ID cannot be changed to another valid one.
  ASSERT_EQ(b.d.write(0x1400, 1, 0x207), 0u);
  EXPECT_EQ(b.d.write(0x1400, 1, 0x208), ac::bad_value);
}

TEST(SimDrive, ModeChangeRefusedWhileHaltIsSet) {
  Bench b;
  ASSERT_EQ(b.d.write(0x6040, 0, 0x0100), 0u);
  EXPECT_EQ(b.d.write(0x6060, 0, 8), ac::device_state);
  ASSERT_EQ(b.d.write(0x6040, 0, 0x0000), 0u);
  EXPECT_EQ(b.d.write(0x6060, 0, 8), 0u);
  EXPECT_EQ(b.d.mode(), 8);
}

TEST(SimDrive, CspFollowsARampWithItsOwnLoop) {
  Bench b;
  b.setup(mode_csp);
  const double rate = 131072.0;  // counts/s: one revolution per second
  for (int k = 0; k < 1000; ++k) b.cycle(static_cast<std::int32_t>(rate * k * 1e-3), 0);
  // After the transient it runs at the commanded speed and, with the velocity
  // feedforward from the interpolation, reaches each target by the next SYNC
  // (a PD loop without feedforward would lag 2ζ/ωn · v ≈ 1400 counts here).
  EXPECT_NEAR(b.d.velocity(), 2 * std::numbers::pi, 0.02 * 2 * std::numbers::pi);
  const double lag_counts = rate * 999e-3 - b.d.position_counts();
  EXPECT_LT(std::fabs(lag_counts), 0.5 * rate * 1e-3);
  EXPECT_EQ(b.d.statusword() & sw::following_error, 0);
  EXPECT_NE(b.d.statusword() & sw::following, 0);
}

TEST(SimDrive, CstTorqueAcceleratesTheInertia) {
  Bench b;
  b.setup(mode_cst);
  for (int k = 0; k < 100; ++k) b.cycle(0, 500);  // 0.635 N·m
  // ω = τ/J · t = 0.635 / 2e-4 · 0.1 s (the first cycle's torque arrives at SYNC 1)
  EXPECT_NEAR(b.d.velocity(), 0.635 / 2e-4 * 0.1, 0.02 * 317.5);
  EXPECT_NEAR(b.d.applied_torque(), 0.635, 1e-9);
}

TEST(SimDrive, TorqueClampedToMaxTorque) {
  Bench b;
  b.setup(mode_cst);
  ASSERT_EQ(b.d.write(0x6072, 0, 1000), 0u);  // 1.27 N·m
  b.cycle(0, 2500);
  b.cycle(0, 2500);
  EXPECT_NEAR(b.d.applied_torque(), 1.27, 1e-9);
}

TEST(SimDrive, ShortRpdoIsAnEmcyNotApplied) {
  Bench b;
  b.setup(mode_csp);
  const auto before = b.d.emcy_sent();
  can::Frame r = can::make_frame(0x207, 3);
  b.m.send(r);
  b.d.process(b.hub.now());
  EXPECT_EQ(b.d.emcy_sent(), before + 1);
  EXPECT_EQ(b.d.rpdos(), 0u);
}

TEST(SimDrive, HeartbeatAtTheConfiguredPeriod) {
  Bench b;
  ASSERT_EQ(b.d.write(0x1017, 0, 10), 0u);
  can::Frame f;
  while (b.m.poll(f) == can::RecvStatus::Ok) {}
  int beats = 0;
  for (int k = 0; k < 100; ++k) {
    b.hub.advance(1ms);
    b.d.tick(b.hub.now());
    while (b.m.poll(f) == can::RecvStatus::Ok)
      if (f.id == 0x707) {
        ++beats;
        EXPECT_EQ(f.data[0], 0x7F);
      }
  }
  EXPECT_EQ(beats, 10);
}

// CiA 402 (issue 14 item 4): Enable operation in Ready to switch on takes
// transitions 3 and 4, as one command.
TEST(SimDrive, EnableOperationFromReadyToSwitchOnTakesThreeAndFour) {
  Bench b;
  ASSERT_EQ(b.d.write(0x6060, 0, 8), 0u);
  ASSERT_EQ(b.d.write(0x6040, 0, cw::shutdown), 0u);
  ASSERT_EQ(b.d.state(), Cia402State::ReadyToSwitchOn);
  ASSERT_EQ(b.d.write(0x6040, 0, cw::enable_operation), 0u);
  EXPECT_EQ(b.d.state(), Cia402State::OperationEnabled);
  EXPECT_EQ(decode_state(b.d.statusword()), Cia402State::OperationEnabled);
}

// A stop on the drive's own motor under a constant load (gravity-like): the
// ramp on 0x6085, then Switch on disabled with the brake holding: the
// position stays put, SYNC after SYNC (no drift in Switch on disabled).
TEST(SimDrive, StoppedMotorIsHeldByItsBrake) {
  Bench b;
  b.setup(mode_cst);
  const double load = -0.4;  // [N·m]
  auto step = [&] {
    b.m.send(can::make_frame(0x080, 0));
    b.d.process(b.hub.now());
    b.d.step_motor(1e-3, load);
    b.hub.advance(1ms);
  };
  ASSERT_EQ(b.d.write(0x6071, 0, 600), 0u);  // 0.76 N·m
  for (int k = 0; k < 50; ++k) step();
  ASSERT_GT(b.d.velocity(), 50.0);
  const double w0 = b.d.velocity();
  std::uint32_t decel = 0;
  ASSERT_EQ(b.d.read(0x6085, 0, decel), 0u);
  const double a = decel * 2 * std::numbers::pi / 131072;  // [rad/s²]
  ASSERT_EQ(b.d.write(0x6040, 0, cw::quick_stop), 0u);
  int k = 0;
  for (; k < 500 && b.d.state() == Cia402State::QuickStopActive; ++k) step();
  EXPECT_EQ(b.d.state(), Cia402State::SwitchOnDisabled);
  // The 0x6085 ramp, the hold settling, then 10 ms at standstill.
  EXPECT_GT(k * 1e-3, w0 / a + 0.01);
  EXPECT_LT(k * 1e-3, w0 / a + 0.05);
  EXPECT_TRUE(b.d.brake_engaged());
  const std::int32_t held = b.d.position_counts();
  for (int j = 0; j < 200; ++j) step();
  EXPECT_EQ(b.d.position_counts(), held);
  EXPECT_EQ(b.d.applied_torque(), 0.0);
}

// CiA 402 value ranges (issue 14 item 8): option codes and decelerations.
TEST(SimDrive, StopObjectsAreRangeChecked) {
  Bench b;
  EXPECT_EQ(b.d.write(0x605A, 0, 9), ac::value_too_high);
  EXPECT_EQ(b.d.write(0x605A, 0, static_cast<std::uint16_t>(-1)), ac::value_too_low);
  EXPECT_EQ(b.d.write(0x605A, 0, 6), 0u);
  EXPECT_EQ(b.d.write(0x605D, 0, 0), ac::value_too_low);
  EXPECT_EQ(b.d.write(0x605D, 0, 5), ac::value_too_high);
  EXPECT_EQ(b.d.write(0x605E, 0, 5), ac::value_too_high);
  EXPECT_EQ(b.d.write(0x605E, 0, 0), 0u);
  EXPECT_EQ(b.d.write(0x6085, 0, 0), ac::value_too_low);
  EXPECT_EQ(b.d.write(0x6085, 0, 1000000), 0u);
  std::uint32_t v = 0;
  ASSERT_EQ(b.d.read(0x605A, 0, v), 0u);
  EXPECT_EQ(v, 6u);
}
