// Unhappy runs: refused before any motion, or stopped on a fault with every
// drive quick-stopped within a cycle and every row up to it in the log.
#include <csignal>
#include <fstream>

#include "lindelta/canopen/cia402.hpp"
#include "run_fixture.hpp"

using namespace lindelta;
using canopen::Cia402State;

namespace {

bool quick_stop_cw(std::uint16_t cw) { return (cw & 0x86) == 0x02; }  // bits 1 set, 2 clear, 7 clear

// Watches the simulated drives every cycle.
struct Watch {
  bool ever_enabled = false;
  std::int32_t first_target[3] = {0, 0, 0};
  bool target_changed = false;
  std::uint64_t injected_at = 0;     // cycle of the injection (0: none yet)
  std::uint64_t quick_stop_at[3] = {0, 0, 0};
  std::uint64_t cycles = 0;

  void see(std::uint64_t cycle, sim::Rig* rig) {
    cycles = cycle;
    for (int i = 0; i < 3; ++i) {
      const sim::SimDrive& d = rig->drive(i);
      ever_enabled = ever_enabled || d.state() == Cia402State::OperationEnabled;
      if (d.last_sync().count == 1) first_target[i] = d.last_sync().target_position;
      if (d.last_sync().count > 1 && d.last_sync().target_position != first_target[i] &&
          d.last_sync().rpdo_fresh)
        target_changed = true;
      if (injected_at && !quick_stop_at[i] && quick_stop_cw(d.last_sync().controlword)) quick_stop_at[i] = cycle;
    }
  }
};

std::size_t csv_rows(const std::string& dir) {
  std::ifstream f(dir + "/run.csv");
  std::size_t n = 0;
  for (std::string line; std::getline(f, line);) ++n;
  return n ? n - 1 : 0;
}

TEST(RunRefuses, APathThatLeavesTheWorkspaceBeforeAnyMotion) {
  auto o = test::fast_options("spiral", DriveMode::Csp, "leaves");
  o.duration = 9.0;  // the spiral keeps descending: singular past t ≈ 5 s
  Watch w;
  o.hooks.on_cycle = [&](const run::CycleView& v) {
    const std::uint64_t c = v.cycle;
    sim::Rig* rig = v.rig; w.see(c, rig); };
  const run::RunResult r = run::run(test::shipped_setup(), o);
  EXPECT_FALSE(r.completed);
  EXPECT_FALSE(r.moved);
  EXPECT_EQ(r.status, run::ExitStatus::Refused);
  EXPECT_NE(r.error.find("refusing to move"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("(path)"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("singular"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("t = "), std::string::npos) << r.error;
  EXPECT_FALSE(w.ever_enabled);
  EXPECT_FALSE(w.target_changed);  // no RPDO with a new target reached a drive
  EXPECT_GT(w.cycles, 0u);         // the PDOs were exchanged (positions read)
  std::filesystem::remove_all(o.out_dir);
}

TEST(RunRefuses, ADriveInFault) {
  auto o = test::fast_options("load-x", DriveMode::Csp, "prefault");
  Watch w;
  o.hooks.on_cycle = [&](const run::CycleView& v) {
    const std::uint64_t c = v.cycle;
    sim::Rig* rig = v.rig;
    if (c == 2) rig->drive(1).inject_fault(0x2310, true);  // overcurrent, persistent
    w.see(c, rig);
  };
  const run::RunResult r = run::run(test::shipped_setup(), o);
  EXPECT_FALSE(r.moved);
  EXPECT_NE(r.error.find("refusing to move"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("node 2"), std::string::npos) << r.error;
  EXPECT_FALSE(w.ever_enabled);
  std::filesystem::remove_all(o.out_dir);
}

TEST(RunRefuses, SliderPositionsOutsideTheRails) {
  auto o = test::fast_options("load-x", DriveMode::Csp, "travel");
  o.hooks.on_cycle = [&](const run::CycleView& v) {
    const std::uint64_t c = v.cycle;
    sim::Rig* rig = v.rig;
    if (c == 1) {  // parked with slider 1 above its soft limit (0.30 m)
      Vec3 d = rig->plant().d();
      d[0] = 0.27;
      rig->place(d);
    }
  };
  const run::RunResult r = run::run(test::shipped_setup(), o);
  EXPECT_FALSE(r.moved);
  EXPECT_NE(r.error.find("actual slider positions"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("outside rail travel"), std::string::npos) << r.error;
  std::filesystem::remove_all(o.out_dir);
}

// Injects `what` once the path is running; the run must end in a quick stop.
run::RunResult run_with(const char* tag, DriveMode mode, const std::function<void(sim::Rig&)>& what,
                        Watch& w, std::string& dir, const run::StopRequest* stop = nullptr) {
  auto o = test::fast_options("load-x", mode, tag);
  dir = o.out_dir;
  o.stop = stop;
  o.hooks.on_cycle = [&](const run::CycleView& v) {
    const std::uint64_t c = v.cycle;
    const double t = v.t;
    sim::Rig* rig = v.rig;
    if (!w.injected_at && t > 5.5) {  // inside the path (approach ≈ 5 s)
      what(*rig);
      w.injected_at = c;
    }
    w.see(c, rig);
  };
  return run::run(test::shipped_setup(), o);
}

void expect_stopped_and_logged(const run::RunResult& r, const Watch& w, const std::string& dir,
                               std::uint64_t max_cycles_to_stop) {
  EXPECT_TRUE(r.moved);
  EXPECT_FALSE(r.completed);
  ASSERT_GT(w.injected_at, 0u);
  for (int i = 0; i < 3; ++i) {
    ASSERT_GT(w.quick_stop_at[i], 0u) << "drive " << i + 1 << " never got a quick stop";
    EXPECT_LE(w.quick_stop_at[i] - w.injected_at, max_cycles_to_stop) << "drive " << i + 1;
  }
  // Every row the cycle produced is on disk: consecutive cycles, none dropped.
  EXPECT_EQ(r.report.cycles.ring_drops, 0u);
  EXPECT_EQ(csv_rows(dir), r.rows.size());
  ASSERT_FALSE(r.rows.empty());
  for (std::size_t k = 1; k < r.rows.size(); ++k) ASSERT_EQ(r.rows[k].cycle, r.rows[k - 1].cycle + 1);
  bool saw_path = false, saw_fault = false;
  for (const auto& row : r.rows) {
    saw_path = saw_path || row.segment == run::Segment::Path;
    saw_fault = saw_fault || row.segment == run::Segment::Fault;
  }
  EXPECT_TRUE(saw_path);
  EXPECT_TRUE(saw_fault);
  std::filesystem::remove_all(dir);
}

TEST(RunStops, OnADriveFaultMidRun) {
  for (DriveMode mode : {DriveMode::Csp, DriveMode::Cst}) {
    Watch w;
    std::string dir;
    const run::RunResult r = run_with("fault", mode, [](sim::Rig& rig) { rig.drive(2).inject_fault(0x7121); }, w, dir);
    EXPECT_NE(r.error.find("node 3"), std::string::npos) << r.error;
    EXPECT_EQ(r.status, run::ExitStatus::FaultStop);
    // The EMCY arrives with the next read: the quick stop goes out in that
    // cycle's write and reaches the drives at that cycle's SYNC.
    expect_stopped_and_logged(r, w, dir, 2);
  }
}

TEST(RunStops, OnALostHeartbeat) {
  Watch w;
  std::string dir;
  const run::RunResult r = run_with("heartbeat", DriveMode::Csp, [](sim::Rig& rig) { rig.drive(0).set_heartbeat(false); }, w, dir);
  EXPECT_NE(r.error.find("heartbeat"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("node 1"), std::string::npos) << r.error;
  // Consumer time 150 ms + the producer's last 50 ms period, then one cycle.
  expect_stopped_and_logged(r, w, dir, 202);
}

TEST(RunStops, OnCtrlC) {
  run::StopRequest stop;
  Watch w;
  std::string dir;
  const run::RunResult r = run_with("sigint", DriveMode::Cst, [&](sim::Rig&) { stop.request(SIGINT); }, w, dir, &stop);
  EXPECT_NE(r.error.find("operator"), std::string::npos) << r.error;
  EXPECT_EQ(r.status, run::ExitStatus::OperatorStop);
  expect_stopped_and_logged(r, w, dir, 2);
}

}  // namespace
