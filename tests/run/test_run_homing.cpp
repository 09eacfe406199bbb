// Whole runs on the simulated machine with incremental encoders and a hidden
// random start (sim.start_position: random): refused before homing; with
// --home every cycle's reported position is the true slider position within
// one count and the load test agrees as with absolute encoders; a drive
// rebooted after homing makes the next motion refuse, naming it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>

#include "lindelta/canopen/units.hpp"
#include "lindelta/run/report.hpp"
#include "lindelta/run/stop_request.hpp"
#include "lindelta/sim/fault_script.hpp"
#include "lindelta/sim/rig.hpp"
#include "run_fixture.hpp"

using namespace lindelta;

namespace {

Setup incremental_setup(unsigned seed) {
  Setup s = test::shipped_setup();
  for (auto& a : s.config.axis) a.encoder = canopen::EncoderKind::Incremental;
  s.config.sim.random_start = true;
  s.config.sim.seed = seed;
  return s;
}

// The slider position drive i's reported count means, against the machine's truth [counts].
double count_error(const Setup& s, sim::Rig& rig, int i) {
  const canopen::AxisConfig& a = s.config.axis[static_cast<std::size_t>(i)];
  const canopen::AxisScaling sc{a.counts_per_rev, a.pulley_radius, a.polarity, a.home_offset, a.rated_torque};
  const double d_reported = sc.to_metres(rig.drive(i).position_counts());
  return (d_reported - rig.plant().d()[i]) * sc.counts_per_metre();
}

}  // namespace

TEST(RunHoming, RefusedWithoutHomingNamingTheNode) {
  const lindelta::Setup s = incremental_setup(3);
  run::RunOptions o = test::fast_options("load-x", DriveMode::Csp, "homing-refused");
  const run::RunResult r = run::run(s, o);
  EXPECT_FALSE(r.completed);
  EXPECT_FALSE(r.moved);
  EXPECT_EQ(r.status, run::ExitStatus::Refused);
  EXPECT_NE(r.error.find("node 1 not homed (incremental encoder): run `lindelta_ctrl home` or `run --home`"),
            std::string::npos) << r.error;
  std::filesystem::remove_all(o.out_dir);
}

TEST(RunHoming, HomedRunReadsTheTruePositionOnEveryCycle) {
  for (const unsigned seed : {1u, 2u}) {
    const lindelta::Setup s = incremental_setup(seed);
    run::RunOptions o = test::fast_options("load-x", DriveMode::Csp, "homing-run");
    o.home = true;
    bool homed = false, seen_homing = false;
    double before = 0, after = 0;
    long checked = 0;
    o.hooks.on_cycle = [&](const run::CycleView& v) {
      if (!v.rig) return;
      if (v.state == controller::LifecycleState::Homing) seen_homing = true;
      if (seen_homing && v.state != controller::LifecycleState::Homing) homed = true;
      for (int i = 0; i < 3; ++i) {
        const double e = std::fabs(count_error(s, *v.rig, i));
        if (!seen_homing) before = std::max(before, e);
        if (homed) after = std::max(after, e), ++checked;
      }
    };
    const run::RunResult r = run::run(s, o);
    ASSERT_TRUE(r.completed) << r.error;
    // The report's lifecycle section: the steps with cycle and time, each axis' reference before and after.
    const run::HomingReport& h = r.report.lifecycle.homing;
    EXPECT_TRUE(h.requested && h.completed);
    EXPECT_GE(h.steps.size(), 13u);  // requested, 3 configured, enabled, 3 started, 3 attained, standstill, ...
    ASSERT_EQ(h.axes.size(), 3u);
    for (const run::AxisReferenceReport& a : h.axes) EXPECT_TRUE(a.homed && !a.before && a.after) << a.node;
    EXPECT_NE(run::format_report(r.report).find("homing: completed"), std::string::npos);
    const double cpm = 1048576 / (2 * M_PI * 0.031);
    std::printf("seed %u: before homing the counts were %.1f mm off; after, %.3f counts at most over %ld axis-cycles; "
                "correlation %.5f %.5f %.5f\n", seed, before / cpm * 1e3, after, checked, r.report.path.correlation[0],
                r.report.path.correlation[1], r.report.path.correlation[2]);
    // run.csv's rows: the measured d against true_d, the machine's at the instant d was sampled.
    double row_err = 0;
    for (const controller::CycleRecord& row : r.rows) {
      EXPECT_NE(row.segment, controller::Segment::Homing) << "run.csv starts after the homing";
      for (int i = 0; i < 3; ++i) row_err = std::max(row_err, std::fabs(row.d[i] - row.true_d[i]) * cpm);
    }
    std::printf("seed %u: run.csv |d - true_d| <= %.3f counts over %zu rows\n", seed, row_err, r.rows.size());
    EXPECT_GT(r.rows.size(), 10000u);
    EXPECT_LE(row_err, 1.0);
    EXPECT_GT(before / cpm, 0.005) << "the random start is not where count 0 says";
    EXPECT_LE(after, 1.0);
    EXPECT_GT(checked, 30000);
    for (int i = 0; i < 3; ++i) {  // the load-x torque agreement as with absolute encoders (test_run_moves)
      EXPECT_GT(r.report.path.correlation[i], 0.999) << "motor " << i + 1;
      EXPECT_LT(r.report.path.rms_diff[i], 0.05 * r.report.path.rms_model[i]) << "motor " << i + 1;
    }
    std::filesystem::remove_all(o.out_dir);
  }
}

// A drive rebooted after homing (the fault script's `reboot`): it falls
// silent at once (no TPDO within 3 SYNC cycles: the run stops), and its
// boot-up comes 20 ms later (lenient) or 1 s later (a slow drive's boot): the
// run names the lost reference, not the silence, and the motion is refused.
TEST(RunHoming, ADriveRebootedAfterHomingRefusesTheMotionNamingIt) {
  for (const double boot_time : {0.02, 1.0}) {
    lindelta::Setup s = incremental_setup(5);
    s.config.sim.drives[1].boot_time = boot_time;
    run::RunOptions o = test::fast_options("load-x", DriveMode::Csp, "homing-reboot");
    o.home = true;
    bool seen_homing = false, rebooted = false;
    o.hooks.on_cycle = [&](const run::CycleView& v) {
      if (!v.rig) return;
      if (v.state == controller::LifecycleState::Homing) seen_homing = true;
      if (seen_homing && !rebooted && v.state == controller::LifecycleState::Configured) {
        sim::SimDrive* drives[] = {&v.rig->drive(0), &v.rig->drive(1), &v.rig->drive(2)};
        sim::FaultSchedule script({sim::ScriptedFault{.kind = sim::ScriptedFaultKind::Reboot, .node = 2, .at = 0}},
                                  drives);
        script.tick(0, v.rig->now(), [](const std::string&) {});
        rebooted = true;
      }
    };
    const run::RunResult r = run::run(s, o);
    std::printf("after a reboot of node 2 (boot time %.2f s): %s (exit %d)\n", boot_time, r.error.c_str(),
                run::code(r.status));
    EXPECT_TRUE(rebooted);
    EXPECT_FALSE(r.completed);
    EXPECT_EQ(r.final_state, controller::LifecycleState::Aborted) << "nothing enabled after the homing";
    EXPECT_TRUE(r.rows.empty()) << "no motion recorded";
    EXPECT_EQ(r.status, run::ExitStatus::Refused) << r.error;
    EXPECT_EQ(r.cause, controller::Cause::ReferenceLost) << r.error;
    EXPECT_NE(r.error.find("refusing to move: node 2 reference lost: the drive rebooted (boot-up)"), std::string::npos)
        << r.error;
    EXPECT_EQ(r.error.find("TPDO"), std::string::npos) << r.error;
    std::filesystem::remove_all(o.out_dir);
  }
}

// A drive that never reports "homing attained" ends the homing with its
// node and the bits it showed; the drives are stopped, nothing else moves.
TEST(RunHoming, ADriveThatNeverAttainsEndsTheHomingNamingIt) {
  lindelta::Setup s = incremental_setup(4);
  s.config.homing.timeout = 3;
  run::RunOptions o = test::fast_options("load-x", DriveMode::Csp, "homing-nobit12");
  o.home_only = true;
  bool injected = false;
  o.hooks.on_cycle = [&](const run::CycleView& v) {
    if (v.rig && !injected) v.rig->drive(1).set_homing_no_bit12(true), injected = true;
  };
  const run::RunResult r = run::run(s, o);
  std::printf("no bit 12 on node 2: %s (exit %d)\n", r.error.c_str(), run::code(r.status));
  EXPECT_FALSE(r.completed);
  EXPECT_NE(r.error.find("node 2: homing not attained within 3 s"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("bit 12 (homing attained) never"), std::string::npos) << r.error;
  EXPECT_NE(r.status, run::ExitStatus::Ok);
  std::filesystem::remove_all(o.out_dir);
}

// A drive fault and an operator's signal in the middle of the search: the
// same stop as a run's (quick stop, standstill, power off), the cause named,
// the exit status a run would have (6, 7), and no axis left referenced by it.
TEST(RunHoming, AFaultOrASignalMidHomingIsTheStopOfARun) {
  for (const bool signal : {false, true}) {
    const lindelta::Setup s = incremental_setup(6);
    run::RunOptions o = test::fast_options("load-x", DriveMode::Csp, signal ? "homing-signal" : "homing-fault");
    o.home_only = true;
    run::StopRequest stop;
    o.stop = &stop;
    long homing_cycles = 0;
    o.hooks.on_cycle = [&](const run::CycleView& v) {
      if (v.state != controller::LifecycleState::Homing || ++homing_cycles != 300) return;
      if (signal) stop.request(SIGINT);
      else v.rig->drive(2).inject_fault(0x2310);  // over-current on node 3, mid-search
    };
    const run::RunResult r = run::run(s, o);
    std::printf("%s mid-homing: %s (exit %d), final state %s\n", signal ? "SIGINT" : "fault on node 3", r.error.c_str(),
                run::code(r.status), controller::to_string(r.final_state));
    EXPECT_FALSE(r.completed);
    EXPECT_TRUE(r.moved);
    EXPECT_EQ(r.status, signal ? run::ExitStatus::OperatorStop : run::ExitStatus::FaultStop) << r.error;
    if (!signal) {
      EXPECT_NE(r.error.find("node 3"), std::string::npos) << r.error;
    }
    const run::HomingReport& h = r.report.lifecycle.homing;
    EXPECT_TRUE(h.requested && !h.completed);
    for (const run::DriveStopReport& d : r.report.lifecycle.drives) {
      if (!(d.node == 3 && !signal)) {
        EXPECT_TRUE(d.standstill) << "node " << d.node;
      }
    }
    std::filesystem::remove_all(o.out_dir);
  }
}

// A wrong homing offset (node 2's home read 80 mm off, below the rail's travel):
// the measured platform position after homing is checked before anything
// moves, and the run is refused naming the reference.
TEST(RunHoming, AWrongReferenceIsRefusedBeforeAnythingMoves) {
  lindelta::Setup s = incremental_setup(8);
  const canopen::AxisConfig& a = s.config.axis[1];
  s.config.sim.rails[1].home_switch = a.home_offset + a.homing_offset;  // the switch where it truly is ...
  s.config.axis[1].homing_offset -= 0.08;                            // ... the offset 80 mm wrong
  run::RunOptions o = test::fast_options("load-x", DriveMode::Csp, "homing-wrong");
  o.home = true;
  const run::RunResult r = run::run(s, o);
  std::printf("wrong offset on node 2: %s (exit %d)\n", r.error.c_str(), run::code(r.status));
  EXPECT_FALSE(r.completed);
  EXPECT_EQ(r.status, run::ExitStatus::Refused) << r.error;
  EXPECT_NE(r.error.find("after homing the slider positions"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("the reference is wrong"), std::string::npos) << r.error;
  EXPECT_TRUE(r.report.lifecycle.homing.requested);
  EXPECT_FALSE(r.report.lifecycle.homing.completed);
  std::filesystem::remove_all(o.out_dir);
}

// homing.order [3, 1, 2]: one rail after the other, each started once the
// one before it has attained its home.
TEST(RunHoming, OneAfterTheOtherInTheOrderGiven) {
  lindelta::Setup s = incremental_setup(9);
  s.config.lifecycle.home_together = false;
  s.config.lifecycle.home_order = {2, 0, 1};
  run::RunOptions o = test::fast_options("load-x", DriveMode::Csp, "homing-order");
  o.home_only = true;
  const run::RunResult r = run::run(s, o);
  ASSERT_TRUE(r.completed) << r.error;
  std::vector<int> started, attained;
  std::vector<std::uint64_t> start_cycle, attain_cycle;
  for (const run::HomingStepReport& e : r.report.lifecycle.homing.steps) {
    if (e.step.rfind("start", 0) == 0) started.push_back(e.node), start_cycle.push_back(e.cycle);
    if (e.step.rfind("homing attained", 0) == 0) attained.push_back(e.node), attain_cycle.push_back(e.cycle);
  }
  EXPECT_EQ(started, (std::vector<int>{3, 1, 2}));
  EXPECT_EQ(attained, (std::vector<int>{3, 1, 2}));
  ASSERT_EQ(start_cycle.size(), 3u);
  ASSERT_EQ(attain_cycle.size(), 3u);
  EXPECT_GT(start_cycle[1], attain_cycle[0]);
  EXPECT_GT(start_cycle[2], attain_cycle[1]);
  std::filesystem::remove_all(o.out_dir);
}
