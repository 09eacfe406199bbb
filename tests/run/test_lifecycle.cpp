// The lifecycle alone, without a bus: each transition, each timeout, the
// standstill rule and who gets which goal, driven by scripted observations.
#include <gtest/gtest.h>

#include <csignal>

#include "lindelta/controller/lifecycle.hpp"

using namespace lindelta;
using namespace lindelta::controller;
using S = canopen::Cia402State;
using L = LifecycleState;

namespace {

constexpr double kT = 1e-3;

// Scripted drives: their state and speed, reported every cycle unless `silent`.
struct Bench {
  LifecycleConfig cfg;
  Lifecycle lc{cfg, kT, {1, 2, 3}};
  std::uint64_t cycle = 0;
  std::array<S, 3> state{S::SwitchOnDisabled, S::SwitchOnDisabled, S::SwitchOnDisabled};
  std::array<double, 3> speed{0, 0, 0};
  std::array<bool, 3> silent{false, false, false};
  Event fault;
  int signal = 0, signals = 0;
  bool done = false;
  Decision last;

  explicit Bench(LifecycleConfig c = {}) : cfg(c), lc(cfg, kT, {1, 2, 3}) {}

  const Decision& step() {
    Observation o;
    o.cycle = ++cycle;
    o.now = can::Nanos{static_cast<long long>(cycle) * 1000000};
    o.feedback = true;
    for (std::size_t i = 0; i < 3; ++i) o.drive[i] = DriveView{state[i], !silent[i], speed[i]};
    o.fault = fault;
    o.signal = signal;
    o.signals = signals;
    o.motion_done = done;
    o.segment = Segment::Path;
    last = lc.update(o);
    fault = Event{};
    return last;
  }
  void steps(int n) {
    for (int k = 0; k < n; ++k) step();
  }
  // Configured, settled, planned, enabling.
  void to_enabling() {
    ASSERT_TRUE(lc.configured(can::Nanos{0}));
    while (!lc.settled()) step();
    ASSERT_TRUE(lc.ready(can::Nanos{0}));
    ASSERT_TRUE(lc.enable(can::Nanos{0}));
  }
  void to_moving() {
    to_enabling();
    step();
    state.fill(S::OperationEnabled);
    step();
    ASSERT_EQ(lc.state(), L::Moving);
  }
  bool all(DriveGoal g) const { return last.goal[0] == g && last.goal[1] == g && last.goal[2] == g; }
};

TEST(Lifecycle, CompletedRunHoldsTheEndUntilStandstillThenDisables) {
  Bench b;
  EXPECT_EQ(b.lc.state(), L::Unconfigured);
  EXPECT_FALSE(b.lc.ready(can::Nanos{0}));  // not before configured and settled
  b.to_enabling();
  EXPECT_EQ(b.lc.state(), L::Enabling);
  b.step();
  EXPECT_TRUE(b.all(DriveGoal::Enabled));
  EXPECT_FALSE(b.last.follow);
  b.state.fill(S::OperationEnabled);
  b.step();
  EXPECT_EQ(b.lc.state(), L::Moving);
  EXPECT_TRUE(b.last.follow);
  b.speed.fill(0.3);
  b.steps(100);
  EXPECT_EQ(b.lc.state(), L::Moving);
  b.done = true;
  b.speed.fill(0.0005);  // the motion ends at rest
  b.step();
  EXPECT_EQ(b.lc.state(), L::Stopping);
  EXPECT_TRUE(b.all(DriveGoal::Enabled));  // holding the final pose, enabled
  EXPECT_TRUE(b.last.follow);
  EXPECT_FALSE(b.lc.quick_stop());
  // Standstill takes standstill_cycles consecutive cycles below the threshold.
  b.steps(b.cfg.standstill_cycles - 2);
  EXPECT_EQ(b.lc.state(), L::Stopping);
  b.step();
  EXPECT_EQ(b.lc.state(), L::Disabling);
  EXPECT_TRUE(b.all(DriveGoal::DisableVoltage));  // the configured final state
  EXPECT_FALSE(b.last.follow);
  b.state.fill(S::SwitchOnDisabled);
  b.step();
  EXPECT_EQ(b.lc.state(), L::Released);
  EXPECT_EQ(b.lc.outcome().cause, Cause::Completed);
  for (const DriveStop& d : b.lc.drives()) {
    EXPECT_TRUE(d.standstill());
    EXPECT_EQ(d.standstill_cycle - d.stop_cycle, static_cast<std::uint64_t>(b.cfg.standstill_cycles - 1));
    EXPECT_EQ(d.final_state, S::SwitchOnDisabled);
    EXPECT_TRUE(d.ever_enabled);
  }
  // Every transition is in the log, in order, none timed out.
  const L want[] = {L::Configured, L::Ready, L::Enabling, L::Moving, L::Stopping, L::Disabling, L::Released};
  ASSERT_EQ(b.lc.transition_count(), 7);
  for (int k = 0; k < 7; ++k) {
    EXPECT_EQ(b.lc.transition(k).to, want[k]) << k;
    EXPECT_FALSE(b.lc.transition(k).timed_out) << k;
  }
}

TEST(Lifecycle, AFaultQuickStopsEveryDriveInTheSameCycleAndNeverReEnablesTheFaultedOne) {
  Bench b;
  b.to_moving();
  b.speed.fill(0.2);
  b.state[1] = S::Fault;
  b.fault = Event{Cause::Emcy, 2, "node 2: EMCY 0x2310"};
  b.step();
  const std::uint64_t seen = b.cycle;
  EXPECT_EQ(b.lc.state(), L::Stopping);
  EXPECT_TRUE(b.lc.quick_stop());
  EXPECT_FALSE(b.last.follow);
  EXPECT_EQ(b.last.goal[0], DriveGoal::QuickStop);
  EXPECT_EQ(b.last.goal[1], DriveGoal::DisableVoltage);  // in fault: nothing that could enable it
  EXPECT_EQ(b.last.goal[2], DriveGoal::QuickStop);
  EXPECT_EQ(b.lc.stop_cycle(), seen);
  EXPECT_EQ(b.lc.outcome().cause, Cause::Emcy);
  EXPECT_EQ(b.lc.outcome().node, 2);
  EXPECT_EQ(b.lc.outcome().state, L::Moving);
  EXPECT_EQ(b.lc.outcome().cycle, seen);
  EXPECT_STREQ(b.lc.outcome().text, "node 2: EMCY 0x2310");
  // Decelerating in Quick stop active: not at rest while faster than the threshold.
  b.state[0] = b.state[2] = S::QuickStopActive;
  b.steps(200);
  EXPECT_EQ(b.lc.state(), L::Stopping);
  for (int k = 0; k < 50; ++k) {
    b.step();
    EXPECT_NE(b.last.goal[1], DriveGoal::Enabled);
    EXPECT_NE(b.last.goal[1], DriveGoal::QuickStop);
  }
  b.speed.fill(0.0);
  b.steps(b.cfg.standstill_cycles);
  EXPECT_EQ(b.lc.state(), L::Disabling);
  EXPECT_EQ(b.last.goal[1], DriveGoal::DisableVoltage);
  b.state[0] = b.state[2] = S::SwitchOnDisabled;
  b.step();
  EXPECT_EQ(b.lc.state(), L::Faulted);  // a drive is left in fault
  EXPECT_EQ(b.lc.drives()[1].final_state, S::Fault);
  EXPECT_TRUE(b.lc.drives()[1].standstill());
  EXPECT_EQ(b.lc.outcome().cause, Cause::Emcy);  // later observations do not replace the cause
}

TEST(Lifecycle, QuickStopActiveIsNotStandstillUntilTheSpeedSaysSo) {
  Bench b;
  b.to_moving();
  b.signal = SIGINT;
  b.signals = 1;
  b.step();
  b.state.fill(S::QuickStopActive);
  b.speed.fill(0.02);  // sinking at 20 mm/s in Quick stop active
  b.steps(300);
  EXPECT_EQ(b.lc.state(), L::Stopping);
  for (const DriveStop& d : b.lc.drives()) EXPECT_FALSE(d.standstill());
  // One stale cycle (no TPDO) or one fast cycle restarts the count.
  b.speed.fill(0.0);
  b.steps(b.cfg.standstill_cycles - 1);
  b.silent[2] = true;
  b.step();
  b.silent[2] = false;
  b.steps(b.cfg.standstill_cycles - 1);
  EXPECT_EQ(b.lc.state(), L::Stopping);
  EXPECT_TRUE(b.lc.drives()[0].standstill());
  EXPECT_FALSE(b.lc.drives()[2].standstill());
  b.step();
  EXPECT_EQ(b.lc.state(), L::Disabling);
}

TEST(Lifecycle, AStandstillThatNeverComesTimesOutAndThePowerGoesOffAnyway) {
  Bench b;
  b.to_moving();
  b.fault = Event{Cause::HeartbeatLost, 1, "node 1: heartbeat lost"};
  b.step();
  const std::uint64_t stop = b.cycle;
  b.state.fill(S::QuickStopActive);
  b.speed.fill(0.05);
  while (b.lc.state() == L::Stopping) b.step();
  EXPECT_EQ(b.lc.state(), L::Disabling);
  EXPECT_NEAR(static_cast<double>(b.cycle - stop) * kT, b.cfg.standstill_timeout, 1e-9);
  const Transition& tr = b.lc.transition(b.lc.transition_count() - 1);
  EXPECT_EQ(tr.from, L::Stopping);
  EXPECT_TRUE(tr.timed_out);
  EXPECT_TRUE(b.all(DriveGoal::DisableVoltage));
  b.state.fill(S::SwitchOnDisabled);
  b.step();
  EXPECT_EQ(b.lc.state(), L::Faulted);  // no confirmed standstill: not a clean release
}

TEST(Lifecycle, ADriveThatWillNotDisableEndsFaultedAtTheTimeout) {
  LifecycleConfig c;
  c.final_state = FinalState::Shutdown;
  Bench b(c);
  b.to_moving();
  b.done = true;
  b.steps(c.standstill_cycles);
  ASSERT_EQ(b.lc.state(), L::Disabling);
  EXPECT_TRUE(b.all(DriveGoal::Shutdown));
  b.state = {S::ReadyToSwitchOn, S::SwitchOnDisabled, S::ReadyToSwitchOn};  // drive 2 stops one step short
  const std::uint64_t start = b.cycle;
  while (!b.lc.finished()) b.step();
  EXPECT_EQ(b.lc.state(), L::Faulted);
  EXPECT_NEAR(static_cast<double>(b.cycle - start) * kT, c.disable_timeout, 1e-9);
  EXPECT_TRUE(b.lc.transition(b.lc.transition_count() - 1).timed_out);
  EXPECT_NE(b.lc.drives()[0].final_cycle, 0u);
  EXPECT_EQ(b.lc.drives()[1].final_cycle, 0u);
}

TEST(Lifecycle, ASignalBeforeEnablingAbortsWithNoDriveEverAskedToEnable) {
  for (int when = 0; when < 3; ++when) {
    Bench b;
    ASSERT_TRUE(b.lc.configured(can::Nanos{0}));
    b.steps(3);
    if (when >= 1) {
      while (!b.lc.settled()) b.step();
    }
    if (when == 2) {
      ASSERT_TRUE(b.lc.ready(can::Nanos{0}));
    }
    b.signal = SIGTERM;
    b.signals = 1;
    b.step();
    EXPECT_EQ(b.lc.state(), L::Aborted) << when;
    EXPECT_TRUE(b.all(DriveGoal::DisableVoltage));
    EXPECT_EQ(b.lc.outcome().cause, Cause::Operator);
    EXPECT_EQ(b.lc.outcome().signal, SIGTERM);
    EXPECT_FALSE(b.lc.enable(can::Nanos{0}));
    b.steps(10);
    EXPECT_TRUE(b.all(DriveGoal::DisableVoltage));
    EXPECT_EQ(b.lc.stop_cycle(), 0u);
  }
}

TEST(Lifecycle, ASecondSignalNeverCutsTheStopShort) {
  Bench b;
  b.to_moving();
  b.signal = SIGINT;
  b.signals = 1;
  b.step();
  b.state.fill(S::QuickStopActive);
  b.speed.fill(0.1);
  b.steps(20);
  b.signals = 2;  // SIGTERM: the first signal number stays
  b.steps(20);
  EXPECT_EQ(b.lc.state(), L::Stopping);
  EXPECT_TRUE(b.all(DriveGoal::QuickStop));
  b.speed.fill(0);
  b.steps(b.cfg.standstill_cycles);
  b.state.fill(S::SwitchOnDisabled);
  b.step();
  EXPECT_EQ(b.lc.state(), L::Released);
  EXPECT_EQ(b.lc.outcome().signal, SIGINT);
  EXPECT_EQ(b.lc.outcome().later_signals, 1);
}

TEST(Lifecycle, EnablingTimesOutNamingTheDriveThatDidNotEnable) {
  Bench b;
  b.to_enabling();
  b.state = {S::OperationEnabled, S::SwitchedOn, S::OperationEnabled};
  const std::uint64_t start = b.cycle;
  while (b.lc.state() == L::Enabling) b.step();
  EXPECT_EQ(b.lc.state(), L::Stopping);
  EXPECT_NEAR(static_cast<double>(b.cycle - start) * kT, b.cfg.enable_timeout, 1e-9);
  EXPECT_EQ(b.lc.outcome().cause, Cause::Timeout);
  EXPECT_EQ(b.lc.outcome().node, 2);
  EXPECT_NE(std::string(b.lc.outcome().text).find("switched on"), std::string::npos) << b.lc.outcome().text;
  EXPECT_TRUE(b.lc.transition(b.lc.transition_count() - 1).timed_out);
  EXPECT_TRUE(b.all(DriveGoal::QuickStop));
}

TEST(Lifecycle, NoFeedbackBeforeTheTimeoutAbortsNamingTheSilentDrive) {
  Bench b;
  ASSERT_TRUE(b.lc.configured(can::Nanos{0}));
  b.silent[2] = true;
  while (!b.lc.finished()) b.step();
  EXPECT_EQ(b.lc.state(), L::Aborted);
  EXPECT_EQ(b.lc.outcome().cause, Cause::BringUp);
  EXPECT_EQ(b.lc.outcome().node, 3);
  EXPECT_NEAR(static_cast<double>(b.cycle) * kT, b.cfg.feedback_timeout + b.cfg.settle_time, 1.5e-3);
}

TEST(Lifecycle, AFaultWhileHoldingTheEndTurnsIntoAQuickStopAndNamesTheFault) {
  Bench b;
  b.to_moving();
  b.done = true;
  b.step();
  ASSERT_EQ(b.lc.state(), L::Stopping);
  ASSERT_FALSE(b.lc.quick_stop());
  b.steps(5);
  b.fault = Event{Cause::PdoTimeout, 3, "node 3: no TPDO for 3 SYNC cycles"};
  b.step();
  EXPECT_TRUE(b.lc.quick_stop());
  EXPECT_TRUE(b.all(DriveGoal::QuickStop));
  EXPECT_EQ(b.lc.stop_cycle(), b.cycle);
  EXPECT_EQ(b.lc.outcome().cause, Cause::PdoTimeout);
  EXPECT_EQ(b.lc.outcome().node, 3);
}

TEST(Lifecycle, ABeforeMotionFaultAbortsAndAbortIsRefusedOnceEnabling) {
  Bench b;
  ASSERT_TRUE(b.lc.configured(can::Nanos{0}));
  b.state[0] = S::Fault;
  b.fault = Event{Cause::DriveFault, 1, "node 1: drive in fault"};
  b.step();
  EXPECT_EQ(b.lc.state(), L::Aborted);
  EXPECT_EQ(b.lc.outcome().cause, Cause::DriveFault);

  Bench c;
  c.to_enabling();
  EXPECT_FALSE(c.lc.abort(Event{Cause::Refused, 0, "too late"}, can::Nanos{0}));
  EXPECT_EQ(c.lc.state(), L::Enabling);
}

}  // namespace

namespace {

// A stop the operator began, or the end of a completed motion, that never
// reaches standstill is a fault of its own: the cause says so, and where the
// power went.
TEST(Lifecycle, AnOperatorStopThatNeverReachesStandstillEndsAsATimeoutFault) {
  Bench b;
  b.to_moving();
  b.signal = SIGINT;
  b.signals = 1;
  b.step();
  b.state.fill(S::QuickStopActive);
  b.speed = {0.0, 0.3, 0.0};  // node 2 still slides
  while (b.lc.state() == L::Stopping) b.step();
  EXPECT_EQ(b.lc.outcome().cause, Cause::Timeout);
  EXPECT_EQ(b.lc.outcome().node, 2);
  EXPECT_EQ(b.lc.outcome().signal, SIGINT);  // who began the stop is kept
  const std::string text = b.lc.outcome().text;
  EXPECT_NE(text.find("standstill not confirmed"), std::string::npos) << text;
  EXPECT_NE(text.find("300 mm/s"), std::string::npos) << text;
  EXPECT_NE(text.find("holding brake"), std::string::npos) << text;
  b.state.fill(S::SwitchOnDisabled);
  while (!b.lc.finished()) b.step();
  EXPECT_EQ(b.lc.state(), L::Faulted);
}

TEST(Lifecycle, AFaultStopThatTimesOutKeepsTheFaultAsItsCause) {
  Bench b;
  b.to_moving();
  b.fault = Event{Cause::Emcy, 3, "node 3: EMCY 0x2310"};
  b.step();
  b.state.fill(S::QuickStopActive);
  b.speed.fill(0.05);
  while (!b.lc.finished()) {
    if (b.lc.state() == L::Disabling) b.state.fill(S::SwitchOnDisabled);
    b.step();
  }
  EXPECT_EQ(b.lc.state(), L::Faulted);
  EXPECT_EQ(b.lc.outcome().cause, Cause::Emcy);
}

TEST(Lifecycle, AFinalHoldThatDoesNotSettleBecomesAQuickStop) {
  Bench b;
  b.to_moving();
  b.done = true;
  b.speed = {0.05, 0.0, 0.0};  // node 1 keeps moving while it should hold
  b.step();
  ASSERT_TRUE(b.lc.following());
  const std::uint64_t start = b.cycle;
  while (b.lc.following()) b.step();
  EXPECT_NEAR(static_cast<double>(b.cycle - start + 1) * kT, b.cfg.standstill_timeout, 2 * kT);
  EXPECT_EQ(b.lc.state(), L::Stopping);
  EXPECT_TRUE(b.lc.quick_stop());
  EXPECT_TRUE(b.all(DriveGoal::QuickStop));
  EXPECT_EQ(b.lc.outcome().cause, Cause::Timeout);
  EXPECT_EQ(b.lc.outcome().node, 1);
  EXPECT_NE(std::string(b.lc.outcome().text).find("did not settle"), std::string::npos) << b.lc.outcome().text;
}

// A resident controller: after a final state it starts again, as often as it
// is asked, and keeps the newest transitions.
TEST(Lifecycle, RearmStartsAgainFromEveryFinalState) {
  Bench b;
  EXPECT_FALSE(b.lc.rearm(can::Nanos{0}));  // not before a final state
  for (int round = 0; round < 12; ++round) {
    b.state.fill(S::SwitchOnDisabled);
    b.speed.fill(0);
    if (round == 0) {
      ASSERT_TRUE(b.lc.configured(can::Nanos{0}));
    }
    while (!b.lc.settled()) b.step();
    ASSERT_TRUE(b.lc.ready(can::Nanos{0}));
    ASSERT_TRUE(b.lc.enable(can::Nanos{0}));
    b.step();
    b.state.fill(S::OperationEnabled);
    b.step();
    ASSERT_EQ(b.lc.state(), L::Moving) << round;
    if (round % 2) b.fault = Event{Cause::DriveFault, 2, "node 2: fault"};
    else b.done = true;
    while (!b.lc.finished()) {
      if (b.lc.state() == L::Stopping && !b.lc.following()) b.state.fill(S::QuickStopActive);
      if (b.lc.state() == L::Disabling) b.state.fill(S::SwitchOnDisabled);
      b.step();
    }
    b.done = false;
    EXPECT_EQ(b.lc.state(), L::Released) << round;  // a fault stop that reached standstill is a clean release
    EXPECT_EQ(b.lc.outcome().cause, round % 2 ? Cause::DriveFault : Cause::Completed);
    ASSERT_TRUE(b.lc.rearm(can::Nanos{0}));
    EXPECT_EQ(b.lc.state(), L::Configured);
    EXPECT_EQ(b.lc.outcome().cause, Cause::None);
    EXPECT_FALSE(b.lc.settled());
    EXPECT_EQ(b.lc.stop_cycle(), 0u);
  }
  EXPECT_GT(b.lc.transitions_total(), Lifecycle::max_transitions);
  EXPECT_EQ(static_cast<std::size_t>(b.lc.transition_count()), Lifecycle::max_transitions);
  // Oldest first, each one where the previous ended, the newest the last rearm.
  for (int k = 1; k < b.lc.transition_count(); ++k) EXPECT_EQ(b.lc.transition(k).from, b.lc.transition(k - 1).to) << k;
  EXPECT_EQ(b.lc.transition(b.lc.transition_count() - 1).to, L::Configured);
}

}  // namespace
