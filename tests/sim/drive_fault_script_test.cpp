// A fault script applied to drives on the in-process bus: each fault at its
// time or SYNC count, on its node, undone after its `for`.
#include <gtest/gtest.h>

#include "drive_bench.hpp"
#include "lindelta/sim/fault_script.hpp"

using namespace lindelta;
using namespace lindelta::canopen;
using lindelta::test::DriveBench;
using sim::ScriptedFault;
using sim::ScriptedFaultKind;

namespace {

ScriptedFault at(double t, ScriptedFaultKind k, double duration = 0, std::uint16_t code = 0, bool persistent = false) {
  ScriptedFault f;
  f.kind = k;
  f.node = DriveBench::kNode;
  f.at = t;
  f.duration = duration;
  f.code = code;
  f.persistent = persistent;
  return f;
}

// Runs `b` in CSP for `ms`, the schedule ticking each millisecond (t from 0).
std::vector<std::string> run(DriveBench& b, sim::FaultSchedule& s, int ms, double t0 = 0) {
  std::vector<std::string> said;
  for (int k = 0; k < ms; ++k) {
    s.tick(t0 + k * 1e-3, b.hub.now(), [&](const std::string& x) { said.push_back(x); });
    b.cycle(b.d.position_counts());
  }
  return said;
}

}  // namespace

TEST(FaultSchedule, EachFaultAtItsTimeAndUndone) {
  DriveBench b(sim::DriveProfile::strict());
  b.setup(mode_csp);
  sim::SimDrive* drives[] = {&b.d};
  sim::FaultSchedule s({at(0.010, ScriptedFaultKind::HeartbeatStop, 0.050), at(0.020, ScriptedFaultKind::ShortTpdo, 0.005),
                        at(0.030, ScriptedFaultKind::Warning, 0, 0xFF01)},
                       drives);
  ASSERT_EQ(b.d.write(0x1017, 0, 5), 0u);  // heartbeat every 5 ms
  std::vector<can::Frame> frames;
  std::vector<std::string> said;
  for (int k = 0; k < 100; ++k) {
    s.tick(k * 1e-3, b.hub.now(), [&](const std::string& x) { said.push_back(x); });
    b.cycle(b.d.position_counts());
    for (const can::Frame& f : b.take()) {
      if (f.id == 0x707) {
        EXPECT_TRUE(k < 11 || k >= 60) << "heartbeat at " << k << " ms";
      }
      if (f.id == 0x187) {
        EXPECT_EQ(f.len, k >= 20 && k < 25 ? 7 : 8) << "TPDO at " << k << " ms";
      }
      if (f.id == 0x87) frames.push_back(f);
    }
  }
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].data[0] | frames[0].data[1] << 8, 0xFF01);
  EXPECT_EQ(b.d.state(), Cia402State::OperationEnabled);  // a warning is no fault
  EXPECT_TRUE(s.finished());
  ASSERT_EQ(said.size(), 5u);
  EXPECT_EQ(said[0], "t=0.010 s node 7: heartbeat_stop for 0.05 s (line 0)");
  EXPECT_EQ(said[2], "t=0.025 s node 7: short_tpdo over");
  EXPECT_EQ(said[3], "t=0.030 s node 7: warning 0xFF01 (line 0)");
}

TEST(FaultSchedule, BySyncCount) {
  DriveBench b;
  b.setup(mode_csp);
  sim::SimDrive* drives[] = {&b.d};
  ScriptedFault f = at(-1, ScriptedFaultKind::Emcy, 0, 0x2310);
  f.cycle = b.d.last_sync().count + 50;
  sim::FaultSchedule s({f}, drives);
  int k = 0;
  for (; k < 200 && b.d.state() == Cia402State::OperationEnabled; ++k) {
    s.tick(0, b.hub.now());
    b.cycle(b.d.position_counts());
  }
  EXPECT_EQ(k, 51);  // applied after the 50th SYNC, seen after the next cycle
  const auto e = DriveBench::emcys(b.take());
  ASSERT_FALSE(e.empty());
  EXPECT_EQ(e[0].code, 0x2310);
}

// Persistent EMCY: no reset while it lasts; following_error: bit 13, then
// strict's fault 0x8611; power_stage_loss: fault 0x3220 until it is back.
TEST(FaultSchedule, PersistentFollowingErrorAndPowerStage) {
  {
    DriveBench b;
    b.setup(mode_csp);
    sim::SimDrive* drives[] = {&b.d};
    sim::FaultSchedule s({at(0, ScriptedFaultKind::Emcy, 0.1, 0x4310, true)}, drives);
    run(b, s, 20);
    ASSERT_EQ(b.d.state(), Cia402State::Fault);
    ASSERT_EQ(b.d.write(0x6040, 0, 0x00), 0u);
    ASSERT_EQ(b.d.write(0x6040, 0, 0x80), 0u);
    EXPECT_EQ(b.d.state(), Cia402State::Fault) << "still present";
    run(b, s, 100, 0.02);
    ASSERT_EQ(b.d.write(0x6040, 0, 0x00), 0u);
    ASSERT_EQ(b.d.write(0x6040, 0, 0x80), 0u);
    EXPECT_EQ(b.d.state(), Cia402State::SwitchOnDisabled) << "gone after 0.1 s";
  }
  {
    DriveBench b(sim::DriveProfile::strict());
    b.setup(mode_csp);
    sim::SimDrive* drives[] = {&b.d};
    sim::FaultSchedule s({at(0, ScriptedFaultKind::FollowingError)}, drives);
    run(b, s, 3);
    EXPECT_NE(b.d.statusword() & sw::following_error, 0);
    run(b, s, 20, 0.003);
    EXPECT_NE(b.d.state(), Cia402State::OperationEnabled);
    EXPECT_EQ(b.read(0x603F, 0), 0x8611u);
  }
  {
    DriveBench b;
    b.setup(mode_csp);
    sim::SimDrive* drives[] = {&b.d};
    sim::FaultSchedule s({at(0, ScriptedFaultKind::PowerStageLoss, 0.05)}, drives);
    run(b, s, 10);
    EXPECT_EQ(b.d.state(), Cia402State::Fault);
    EXPECT_EQ(b.d.statusword() & sw::voltage_enabled, 0);
    run(b, s, 60, 0.01);
    EXPECT_NE(b.d.statusword() & sw::voltage_enabled, 0);
  }
}

TEST(FaultSchedule, RebootAndSilence) {
  DriveBench b;  // lenient: boots in 20 ms
  b.setup(mode_csp);
  sim::SimDrive* drives[] = {&b.d};
  sim::FaultSchedule s({at(0, ScriptedFaultKind::Silence, 0.01), at(0.02, ScriptedFaultKind::Reboot)}, drives);
  int first_heard = -1, boot_up = -1;
  for (int k = 0; k < 60; ++k) {
    s.tick(k * 1e-3, b.hub.now());
    b.cycle(b.d.position_counts());
    for (const can::Frame& f : b.take()) {
      if (first_heard < 0) first_heard = k;
      if (f.id == 0x707 && f.len == 1 && f.data[0] == 0) boot_up = k;
    }
  }
  EXPECT_EQ(first_heard, 10);  // silent for 10 ms
  EXPECT_EQ(boot_up, 40);      // rebooted at 20 ms, boot-up 20 ms later
  EXPECT_EQ(b.d.nmt_state(), NmtState::PreOperational);
}

TEST(FaultSchedule, UnknownNodeIsRefused) {
  DriveBench b;
  sim::SimDrive* drives[] = {&b.d};
  ScriptedFault f = at(1, ScriptedFaultKind::Silence);
  f.node = 9;
  f.line = 4;
  try {
    sim::FaultSchedule s({f}, drives, "f.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "f.yaml:4: node: 9 is none of the simulated drives (7)");
  }
}
