// The simulated drive against CiA 301 / CiA 402 where it used to deviate
// (issue 14 items 1, 2, 5, 7, 8; items 3, 4, 6 are in drive_test.cpp and
// stop_test.cpp), each on the in-process bus.
#include "drive_bench.hpp"

#include <numbers>

#include "lindelta/canopen/sdo_abort.hpp"

using namespace lindelta;
using namespace lindelta::canopen;
using lindelta::test::DriveBench;
namespace ac = lindelta::canopen::abort_code;

namespace {

// The master (node 0x7E) produces its heartbeat every 10 ms for `ms`, the
// drive consuming it with a 30 ms consumer time.
void consume_master_heartbeat(DriveBench& b, int ms) {
  ASSERT_EQ(b.d.write(0x1016, 1, 0x7Eu << 16 | 30), 0u);
  for (int k = 0; k < ms; ++k) {
    if (k % 10 == 0) b.m.send(can::make_frame(0x77E, 1, {0x05}));
    b.cycle();
  }
}

}  // namespace

// Item 1: a heartbeat event (EMCY 0x8130, fault by 0x6007 = 1) puts an
// operational drive in pre-operational (0x1029:1 = 0, CiA 301's default): it
// ignores RPDOs and sends no TPDO; with 0x1029:1 = 1 it stays operational, with
// 2 it stops.
TEST(SimDriveCia301, HeartbeatEventFollowsTheErrorBehaviour) {
  for (std::uint32_t behaviour : {0u, 1u, 2u}) {
    DriveBench b;
    ASSERT_EQ(b.d.write(0x1029, 1, behaviour), 0u);
    b.setup(mode_csp);
    consume_master_heartbeat(b, 100);
    ASSERT_EQ(b.d.state(), Cia402State::OperationEnabled);
    b.take();
    b.run(50, true);  // the master is silent, SYNCs go on
    const auto frames = b.take();
    const auto e = DriveBench::emcys(frames);
    ASSERT_EQ(e.size(), 1u) << "behaviour " << behaviour;
    EXPECT_EQ(e[0].code, 0x8130);
    EXPECT_EQ(e[0].register_, 0x11);  // generic + communication
    EXPECT_EQ(b.d.state(), Cia402State::Fault);
    const NmtState want[] = {NmtState::PreOperational, NmtState::Operational, NmtState::Stopped};
    EXPECT_EQ(b.d.nmt_state(), want[behaviour]) << "behaviour " << behaviour;
    const std::uint32_t rpdos = b.d.rpdos();
    b.cycle(0, 0, 0x0000);
    b.cycle(0, 0, 0x0080);  // a fault reset by RPDO
    const auto after = b.take();
    if (behaviour == 1) {
      EXPECT_EQ(b.d.rpdos(), rpdos + 2);
      EXPECT_EQ(b.d.state(), Cia402State::SwitchOnDisabled);
      EXPECT_EQ(DriveBench::count(after, 0x187), 2);
    } else {
      EXPECT_EQ(b.d.rpdos(), rpdos) << "behaviour " << behaviour;
      EXPECT_EQ(b.d.state(), Cia402State::Fault);
      EXPECT_EQ(DriveBench::count(after, 0x187), 0) << "behaviour " << behaviour;
    }
  }
}

// Item 2: event-driven TPDOs (type 255) go out when their data changes, not
// sooner than the inhibit time after the last, and at least every event time.
TEST(SimDriveCia301, EventDrivenTpdoOnChangeInhibitAndTimer) {
  DriveBench b;
  b.setup(mode_csp);
  ASSERT_EQ(b.d.write(0x1801, 2, 255), 0u);
  ASSERT_EQ(b.d.write(0x1801, 3, 50), 0u);  // inhibit 5 ms
  ASSERT_EQ(b.d.write(0x1801, 5, 20), 0u);  // event timer 20 ms
  ASSERT_EQ(b.d.write(0x1801, 1, 0x287), 0u);
  std::vector<int> at;                 // [ms] of each TPDO2
  std::vector<std::uint16_t> words;    // its statusword
  auto run = [&](int from, int to) {
    for (int t = from; t < to; ++t) {
      b.step();
      for (const can::Frame& f : b.take())
        if (f.id == 0x287) {
          at.push_back(t);
          words.push_back(static_cast<std::uint16_t>(f.data[0] | f.data[1] << 8));
          EXPECT_EQ(f.data[2], mode_csp);
        }
    }
  };
  run(0, 61);  // unchanged: the first at once, then every 20 ms
  ASSERT_EQ(at, (std::vector<int>{0, 20, 40, 60}));
  // Two changes 1 ms apart, 1 ms after the last: the first waits out the
  // inhibit time, the second goes with it (one frame, the newest data).
  ASSERT_EQ(b.d.write(0x6040, 0, 0x07), 0u);  // disable operation: switched on
  run(61, 62);
  ASSERT_EQ(b.d.write(0x6040, 0, 0x06), 0u);  // shutdown: ready to switch on
  run(62, 70);
  ASSERT_EQ(at.size(), 5u);
  EXPECT_EQ(at[4], 65);
  EXPECT_EQ(decode_state(words[4]), Cia402State::ReadyToSwitchOn);
  // A change after the inhibit time goes at once; the timer restarts from it.
  ASSERT_EQ(b.d.write(0x6040, 0, 0x00), 0u);  // switch on disabled
  run(70, 91);
  ASSERT_EQ(at.size(), 7u);
  EXPECT_EQ(at[5], 70);
  EXPECT_EQ(decode_state(words[5]), Cia402State::SwitchOnDisabled);
  EXPECT_EQ(at[6], 90);
}

// Item 5: every EMCY carries the error register with the generic bit, 0x1001
// follows the errors present, 0x1003 keeps them newest first; an error gone
// sends 0x0000 with what remains.
TEST(SimDriveCia301, EmcyErrorRegisterAndErrorHistory) {
  DriveBench b;
  b.setup(mode_csp);
  can::Frame shortr = can::make_frame(0x207, 3);
  b.m.send(shortr);
  b.step();
  auto e = DriveBench::emcys(b.take());
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].code, 0x8210);
  EXPECT_EQ(e[0].register_, 0x11);
  EXPECT_EQ(b.read(0x1001, 0), 0x11u);
  EXPECT_NE(b.d.statusword() & sw::warning, 0);
  b.cycle();  // a good RPDO: the length error is gone
  e = DriveBench::emcys(b.take());
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].code, 0x0000);
  EXPECT_EQ(e[0].register_, 0x00);
  EXPECT_EQ(b.read(0x1001, 0), 0u);
  b.d.inject_fault(0x4310);  // excess temperature
  e = DriveBench::emcys(b.take());
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].register_, 0x09);  // generic + temperature
  EXPECT_EQ(b.read(0x1001, 0), 0x09u);
  EXPECT_EQ(b.read(0x603F, 0), 0x4310u);
  EXPECT_EQ(b.read(0x1003, 0), 2u);
  EXPECT_EQ(b.read(0x1003, 1), 0x4310u);  // newest first
  EXPECT_EQ(b.read(0x1003, 2), 0x8210u);
  b.run(20);
  ASSERT_EQ(b.d.state(), Cia402State::Fault);
  ASSERT_EQ(b.d.write(0x6040, 0, 0x00), 0u);
  ASSERT_EQ(b.d.write(0x6040, 0, 0x80), 0u);
  EXPECT_EQ(b.d.state(), Cia402State::SwitchOnDisabled);
  e = DriveBench::emcys(b.take());
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].code, 0x0000);
  EXPECT_EQ(b.read(0x1001, 0), 0u);
  EXPECT_EQ(b.read(0x603F, 0), 0u);
  EXPECT_EQ(b.read(0x1003, 0), 2u);  // history stays until cleared
  EXPECT_EQ(b.d.write(0x1003, 0, 1), ac::bad_value);
  EXPECT_EQ(b.d.write(0x1003, 1, 0), ac::read_only);
  ASSERT_EQ(b.d.write(0x1003, 0, 0), 0u);
  EXPECT_EQ(b.read(0x1003, 0), 0u);
  EXPECT_EQ(b.read(0x1003, 1), 0u);
}

// Item 7: SYNC and EMCY COB-IDs are the objects 0x1005 and 0x1014.
TEST(SimDriveCia301, SyncAndEmcyCobIds) {
  DriveBench b;
  b.setup(mode_csp);
  EXPECT_EQ(b.read(0x1005, 0), 0x80u);
  EXPECT_EQ(b.read(0x1014, 0), 0x87u);
  EXPECT_EQ(b.d.write(0x1005, 0, 0x40000080), ac::bad_value);  // it cannot produce SYNC
  ASSERT_EQ(b.d.write(0x1005, 0, 0x081), 0u);
  b.run(5, true);  // SYNC on 0x080: no longer a SYNC
  EXPECT_EQ(DriveBench::count(b.take(), 0x187), 0);
  for (int k = 0; k < 5; ++k) {
    b.m.send(can::make_frame(0x081, 0));
    b.step();
  }
  EXPECT_EQ(DriveBench::count(b.take(), 0x187), 5);
  ASSERT_EQ(b.d.write(0x1014, 0, 0x95), 0u);
  b.d.inject_fault(0x2310);
  auto f = b.take();
  EXPECT_EQ(DriveBench::emcys(f, 0x95).size(), 1u);
  EXPECT_EQ(DriveBench::emcys(f, 0x87).size(), 0u);
  ASSERT_EQ(b.d.write(0x1014, 0, 0x80000095), 0u);  // EMCY off
  b.d.inject_fault(0x3210);
  EXPECT_EQ(DriveBench::emcys(b.take(), 0x95).size(), 0u);
  // An NMT reset communication restores both.
  b.nmt(NmtCommand::ResetCommunication);
  b.run(50);
  EXPECT_EQ(b.read(0x1005, 0), 0x80u);
  EXPECT_EQ(b.read(0x1014, 0), 0x87u);
}

// Item 8: range checks on 0x60C2:02 and the PDO transmission types.
TEST(SimDriveCia301, InterpolationIndexAndTransmissionTypeRanges) {
  DriveBench b;
  EXPECT_EQ(b.d.write(0x60C2, 2, static_cast<std::uint8_t>(-7)), ac::value_too_low);
  EXPECT_EQ(b.d.write(0x60C2, 2, 1), ac::value_too_high);
  EXPECT_EQ(b.d.write(0x60C2, 1, 0), ac::value_too_low);
  EXPECT_EQ(b.d.write(0x60C2, 2, static_cast<std::uint8_t>(-4)), 0u);
  EXPECT_EQ(b.d.write(0x60C2, 1, 25), 0u);  // 2.5 ms
  for (std::uint32_t t : {241u, 245u, 251u, 252u, 253u}) {
    EXPECT_EQ(b.d.write(0x1400, 2, t), ac::bad_value) << t;
    EXPECT_EQ(b.d.write(0x1800, 2, t), ac::bad_value) << t;
  }
  for (std::uint32_t t : {0u, 1u, 240u, 254u, 255u}) {
    EXPECT_EQ(b.d.write(0x1400, 2, t), 0u) << t;
    EXPECT_EQ(b.d.write(0x1800, 2, t), 0u) << t;
  }
  EXPECT_EQ(b.d.write(0x1029, 1, 3), ac::value_too_high);
  EXPECT_EQ(b.d.write(0x6007, 0, 4), ac::value_too_high);
  EXPECT_EQ(b.d.write(0x6007, 0, static_cast<std::uint16_t>(-1)), ac::value_too_low);
}

// Item 3 on the drive's own motor: 0x605A 1 ramps on 0x6084, 5 stays in
// Quick stop active, 0 lets go at once.
TEST(SimDriveCia301, QuickStopOptionCodes) {
  for (std::int16_t option : {0, 1, 2, 5, 6}) {
    DriveBench b;
    ASSERT_EQ(b.d.write(0x605A, 0, static_cast<std::uint16_t>(option)), 0u);
    ASSERT_EQ(b.d.write(0x6084, 0, 1'000'000), 0u);   // [counts/s²] ≈ 48 rad/s²
    ASSERT_EQ(b.d.write(0x6085, 0, 10'000'000), 0u);  // ≈ 479 rad/s²
    b.setup(mode_cst);
    for (int k = 0; k < 20; ++k) b.cycle(0, 200);  // 0.254 N·m on 2e-4 kg·m² for 20 ms: ≈ 25 rad/s
    const double w0 = b.d.velocity();
    ASSERT_GT(w0, 20.0);
    ASSERT_EQ(b.d.write(0x6040, 0, 0x02), 0u);
    int k = 0;
    for (; k < 2000 && b.d.velocity() > 1e-3; ++k) b.step(true);
    const double a = option == 0 ? 0 : (option == 1 || option == 5 ? 1e6 : 1e7) * 2 * std::numbers::pi / 131072;
    if (option == 0) {
      EXPECT_EQ(b.d.applied_torque(), 0.0);  // coasting until the brake closed (no delay here)
      EXPECT_LE(k, 1);
    } else {
      EXPECT_NEAR(k * 1e-3, w0 / a, 0.2 * w0 / a + 0.02) << "option " << option;
    }
    b.run(30, true);
    const Cia402State want = option >= 5 ? Cia402State::QuickStopActive : Cia402State::SwitchOnDisabled;
    EXPECT_EQ(b.d.state(), want) << "option " << option;
  }
}
