// Every fault class × every phase × both modes, on the in-process bus with the
// simulated drives and robot (run/sim_fault.hpp makes each fault the way it
// happens on a machine). Each run must: begin the stop in the cycle the fault
// is seen (or the next), at every drive that can still hear; bring all three
// drives to standstill and their final state (Switch on disabled, or Fault for
// a drive that faulted); log consecutive rows; and name the cause, the node
// and the phase. A fault seen before enabling ends the run with no drive ever
// enabled.
#include <csignal>
#include <fstream>

#include "lindelta/canopen/cia402.hpp"
#include "lindelta/control/motion_check.hpp"
#include "lindelta/run/sim_fault.hpp"
#include "lindelta/trajectory/paper_trajectory.hpp"
#include "run_fixture.hpp"

using namespace lindelta;
using run::Cause;
using run::FaultClass;
using run::FaultPhase;
using run::LifecycleState;
using S = canopen::Cia402State;

namespace {

constexpr int kAxis = 1;  // the fault is on axis 2 (node 2)
constexpr int kNode = 2;

struct Case {
  FaultClass what;
  FaultPhase when;
  DriveMode mode;
};

std::string name(const Case& c) {
  std::string n = std::string(run::to_string(c.what)) + "_" + run::to_string(c.when) +
                  (c.mode == DriveMode::Csp ? "_csp" : "_cst");
  for (char& ch : n)
    if (ch == '-') ch = '_';
  return n;
}

void PrintTo(const Case& c, std::ostream* os) { *os << name(c); }

Cause expected_cause(const Case& c) {
  switch (c.what) {
    case FaultClass::Emcy: return Cause::Emcy;
    case FaultClass::HeartbeatLost: return Cause::HeartbeatLost;
    case FaultClass::SilentDrive: return Cause::PdoTimeout;
    case FaultClass::ShortTpdo: return Cause::Malformed;
    case FaultClass::FollowingError: return Cause::FollowingError;
    case FaultClass::BusOff: return Cause::BusOff;
    case FaultClass::Workspace: return Cause::Workspace;
    case FaultClass::Signal: return Cause::Operator;
  }
  return Cause::None;
}

// A stop command as the drive latched it: Quick stop or Disable voltage.
bool stop_cw(std::uint16_t cw) { return (cw & 0x02) == 0 || (cw & 0x06) == 0x02; }

// The robot starts 2 cm from where load-x is entered: a short approach keeps the runs quick.
Vec3 near_the_entry() {
  static const Vec3 p = [] {
    const Setup s = test::shipped_setup();
    SpiralPath path = *paper_trajectory("load-x");
    const Motion m = plan_motion(s.robot, Vec3(0, 0, -0.85), path, path.duration(), s.config.cycle_rate,
                                 motion_limits(s.config));
    return Vec3(m.entry.c[0] + Vec3(0, 0, 0.02));
  }();
  return p;
}

struct Timeline {
  std::vector<LifecycleState> state{LifecycleState::Unconfigured};  // after each cycle (index = cycle)
  std::vector<run::Segment> segment{run::Segment::Hold};
  std::uint64_t injected = 0;
  std::vector<std::array<std::uint16_t, 3>> cw{{0, 0, 0}};  // latched by each drive, per cycle
  bool ever_enabled = false;
  std::array<S, 3> last_state{};
  Vec3 last_speed = Vec3::Zero();
};

// One line of the table the binary prints at the end (for the note):
// `build/tests/run/test_fault_matrix --gtest_filter='*path*'`.
struct Row {
  std::string name, seen_phase, end, states;
  long to_seen = -1;          // cycles from the fault to the cycle the run saw it
  long to_stop_command = -1;  // cycles from the fault to the cycle that sent every drive its stop
  double to_standstill = -1;  // [s] the stop command to the last drive's confirmed standstill
};
std::vector<Row>& table() {
  static std::vector<Row> rows;
  return rows;
}

class PrintTable : public ::testing::Environment {
 public:
  void TearDown() override {
    if (table().empty()) return;
    std::printf("\n| case | seen while | fault → seen [cycles] | fault → stop command [cycles] | stop → standstill, slowest drive [s] | final drive states (node 1, 2, 3) | lifecycle |\n|---|---|---:|---:|---:|---|---|\n");
    for (const Row& r : table())
      std::printf("| %s | %s | %ld | %s | %s | %s | %s |\n", r.name.c_str(), r.seen_phase.c_str(), r.to_seen,
                  r.to_stop_command < 0 ? "-" : std::to_string(r.to_stop_command).c_str(),
                  r.to_standstill < 0 ? "-" : fmt_seconds(r.to_standstill).c_str(), r.states.c_str(), r.end.c_str());
  }
  static std::string fmt_seconds(double s) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3f", s);
    return b;
  }
};
const auto* const kPrintTable = ::testing::AddGlobalTestEnvironment(new PrintTable);

class FaultMatrix : public ::testing::TestWithParam<Case> {};

TEST_P(FaultMatrix, StopsAtOnceAndEndsAtStandstillWithThePowerOff) {
  const Case c = GetParam();
  auto o = test::fast_options("load-x", c.mode, "matrix-" + name(c));
  o.sim.start = near_the_entry();
  o.dwell = 0.5;  // a fault in the stop part is seen before the run ends (a heartbeat takes 150-200 ms)
  run::StopRequest stop;
  o.stop = &stop;
  run::SimFault f;
  f.what = c.what;
  f.when = c.when;
  f.axis = kAxis;
  f.after = c.when == FaultPhase::Approach ? 0.2 : c.when == FaultPhase::Path ? 0.1 : c.when == FaultPhase::Stop ? 0.02 : 0;
  const lindelta::Setup setup = test::shipped_setup();
  run::FaultInjector inject(f, 1e-3, setup.robot.chain[kAxis].d_max, setup.config.axis[kAxis]);
  Timeline tl;
  o.hooks.on_cycle = [&](const run::CycleView& v) {
    tl.state.push_back(v.state);
    tl.cw.push_back({v.rig->drive(0).last_sync().controlword, v.rig->drive(1).last_sync().controlword,
                     v.rig->drive(2).last_sync().controlword});
    tl.segment.push_back(v.segment);
    if (inject.tick(*v.rig, v.cycle, v.state, v.segment)) {
      tl.injected = v.cycle;
      if (c.what == FaultClass::Signal) stop.request(SIGINT);
    }
    for (int i = 0; i < 3; ++i) {
      const sim::SimDrive& d = v.rig->drive(i);
      tl.ever_enabled = tl.ever_enabled || d.state() == S::OperationEnabled;
      tl.last_state[i] = d.state();
    }
    tl.last_speed = v.rig->plant().dd();
  };
  const run::RunResult r = run::run(setup, o);
  const run::LifecycleReport& lr = r.report.lifecycle;
  SCOPED_TRACE(r.error + "\n" + run::format_lifecycle(lr));
  ASSERT_GT(tl.injected, 0u) << "the fault was never injected";
  EXPECT_FALSE(r.completed);

  // The outcome names the cause, the node and the phase it was seen in.
  EXPECT_EQ(r.cause, expected_cause(c)) << run::to_string(r.cause);
  const bool one_drive = c.what != FaultClass::BusOff && c.what != FaultClass::Signal;
  EXPECT_EQ(lr.node, one_drive ? kNode : 0);
  ASSERT_GE(lr.seen_cycle, tl.injected);
  const std::size_t before = static_cast<std::size_t>(lr.seen_cycle - 1);
  const LifecycleState seen_in = tl.state.at(before);
  const std::string want_phase = seen_in == LifecycleState::Moving ? std::string("moving (") + run::to_string(tl.segment.at(before)) + ")"
                                 : seen_in == LifecycleState::Stopping ? "holding the final pose"
                                 : seen_in == LifecycleState::Configured ? "reading the start position"
                                                                         : run::to_string(seen_in);
  EXPECT_EQ(lr.seen_while, want_phase);
  // What a drive or the bus reports at once is seen within a few cycles, in the
  // phase it happened in; a lost heartbeat takes the consumer time, a sagging
  // axis until it leaves the window.
  const bool delayed = c.what == FaultClass::HeartbeatLost || c.what == FaultClass::FollowingError;
  const std::uint64_t settle = 12;  // a start position is taken after 10 fresh cycles
  EXPECT_LE(lr.seen_cycle - tl.injected, c.what == FaultClass::HeartbeatLost ? 205u : delayed ? 500u
                                         : c.when == FaultPhase::BringUp ? settle : 4u);
  if (!delayed && c.when != FaultPhase::BringUp) {
    EXPECT_NE(lr.seen_while.find(run::to_string(c.when)), std::string::npos) << "seen in another phase: " << lr.seen_while;
  }

  if (seen_in < LifecycleState::Enabling) {
    // Seen before enabling: nothing was ever enabled, no stop was needed.
    EXPECT_EQ(r.final_state, LifecycleState::Aborted);
    EXPECT_FALSE(tl.ever_enabled);
    EXPECT_FALSE(r.moved);
    EXPECT_EQ(lr.stop_cycle, 0u);
    EXPECT_EQ(r.status, c.what == FaultClass::Signal ? run::ExitStatus::OperatorStop : run::ExitStatus::Refused);
  } else {
    EXPECT_EQ(r.status, c.what == FaultClass::Signal ? run::ExitStatus::OperatorStop : run::ExitStatus::FaultStop);
    // The stop began in the cycle the fault was seen (or the next), at every drive that still hears the bus.
    EXPECT_LE(lr.stop_cycle - lr.seen_cycle, 1u);
    for (int i = 0; i < 3; ++i) {
      const bool deaf = c.what == FaultClass::BusOff || (c.what == FaultClass::SilentDrive && i == kAxis);
      // (A drive whose TPDO is short still hears its RPDO: it is checked.)
      if (deaf) continue;
      const auto k = static_cast<std::size_t>(i);
      const std::size_t seen = static_cast<std::size_t>(lr.seen_cycle);
      EXPECT_FALSE(stop_cw(tl.cw.at(seen - 1)[k])) << "drive " << i + 1 << " was not being enabled or moving";
      EXPECT_TRUE(stop_cw(tl.cw.at(seen)[k]) || stop_cw(tl.cw.at(seen + 1)[k])) << "drive " << i + 1;
    }
  }
  // Every drive at standstill in its final state: the report and the simulated machine agree.
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE("drive " + std::to_string(i + 1));
    const S s = tl.last_state[static_cast<std::size_t>(i)];
    EXPECT_TRUE(s == S::SwitchOnDisabled || s == S::Fault) << canopen::to_string(s);
    EXPECT_LT(std::abs(tl.last_speed[i]), 1e-4) << "slider still moving";
    const run::DriveStopReport& d = lr.drives[static_cast<std::size_t>(i)];
    // Nothing (valid) heard from it any more: the report cannot know its state.
    if ((c.what == FaultClass::SilentDrive || c.what == FaultClass::ShortTpdo) && i == kAxis) {
      if (seen_in >= LifecycleState::Enabling) {
        EXPECT_FALSE(d.reachable);
      }
      continue;
    }
    EXPECT_EQ(d.final_state, canopen::to_string(s));
    if (seen_in >= LifecycleState::Enabling) {
      EXPECT_TRUE(d.standstill);
    }
  }
  // The table line.
  Row row{name(c), lr.seen_while, lr.final_state, "", static_cast<long>(lr.seen_cycle - tl.injected), -1, -1};
  for (int i = 0; i < 3; ++i) {
    const run::DriveStopReport& d = lr.drives[static_cast<std::size_t>(i)];
    row.states += (i ? ", " : "") + (d.reachable ? d.final_state : std::string("not heard (") + canopen::to_string(tl.last_state[static_cast<std::size_t>(i)]) + ")");
  }
  if (lr.stop_cycle) {
    row.to_stop_command = static_cast<long>(lr.stop_cycle - tl.injected);
    for (const run::DriveStopReport& d : lr.drives) row.to_standstill = std::max(row.to_standstill, d.stop_time);
  }
  table().push_back(row);

  // Every row is on disk, consecutive.
  EXPECT_EQ(r.report.cycles.ring_drops, 0u);
  EXPECT_EQ(r.report.rows_written, r.rows.size());
  for (std::size_t k = 1; k < r.rows.size(); ++k) ASSERT_EQ(r.rows[k].cycle, r.rows[k - 1].cycle + 1);
  std::filesystem::remove_all(o.out_dir);
}

std::vector<Case> all_cases() {
  std::vector<Case> v;
  for (FaultClass w : {FaultClass::Emcy, FaultClass::HeartbeatLost, FaultClass::SilentDrive, FaultClass::ShortTpdo,
                       FaultClass::FollowingError, FaultClass::BusOff, FaultClass::Workspace, FaultClass::Signal})
    for (FaultPhase p : {FaultPhase::BringUp, FaultPhase::Enabling, FaultPhase::Approach, FaultPhase::Path, FaultPhase::Stop})
      for (DriveMode m : {DriveMode::Csp, DriveMode::Cst}) v.push_back({w, p, m});
  return v;
}

INSTANTIATE_TEST_SUITE_P(EveryClassEveryPhase, FaultMatrix, ::testing::ValuesIn(all_cases()),
                         [](const auto& info) { return name(info.param); });

}  // namespace
