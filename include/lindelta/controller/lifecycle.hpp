// The controller's lifecycle (ros2_control's managed-node lifecycle is the
// model), and the only place that decides the CiA 402 goal of every drive:
//
//   Unconfigured ─configured()→ Configured ─ready()→ Ready ─enable()→ Enabling
//     → Moving → Stopping → Disabling → Released
//   any state before Enabling ─fault / signal / abort()→ Aborted (nothing enabled)
//   Stopping / Disabling ─a drive in fault, out of reach, or a timeout→ Faulted
//   Released / Faulted / Aborted ─rearm()→ Configured (a resident controller)
//   Configured ─home()→ Homing → Configured (referenced), or the stop below
//
// Homing (docs/homing.md) walks through its steps, each with a timeout:
// Preparing (the master configures each drive for mode 6 by SDO in the
// cycle; power off), Enabling (every homed drive to Operation enabled in the
// same cycle), Running (the start, bit 4, given to every drive in the same
// cycle, or one after another in LifecycleConfig::home_order; the master
// watches bits 10/12/13), Settling (standstill, as a stop confirms it),
// PoweringOff (the final state's goal), Restoring (the run's mode back): then
// Configured, the feedback to settle again. A fault or a signal while a drive
// is powered is the quick stop of a run (→ Stopping → Disabling → Released /
// Faulted); before any is powered it ends in Aborted.
//
// Requested transitions (configured, ready, enable, abort, rearm) only change
// the state; update() is called once per cycle with what the cycle observed
// and returns each drive's goal and whether setpoints are sent.
// Every transition is logged with its cycle, bus time and result; every timed
// state has a timeout that is checked in update(). Pure logic: no bus, no
// clock of its own, noexcept and allocation-free after construction.
//
// The stop: every drive gets its stop goal in the same cycle (the same SYNC).
// After a fault or a signal that is Quick stop; at the end of a completed
// motion it is holding the final pose. A drive is at standstill once its speed
// estimate has stayed below standstill_velocity for standstill_cycles cycles,
// each with a fresh TPDO, in a state that produces no motion of its own
// (Quick stop active, or what the drive's quick stop option code took it to,
// or Fault); holding the final pose it must be Operation enabled. A hold that
// does not settle within standstill_timeout becomes a quick stop (a fault:
// Timeout); a quick stop that does not reach standstill within it is a fault
// too, and the power is then taken off anyway — the holding brakes stop the
// axes, as a safe stop 1 escalates to safe torque off. Then every
// drive is sent Shutdown or Disable voltage (LifecycleConfig::final_state); a
// drive in Fault (or Fault reaction active) only ever gets Disable voltage, so
// nothing here can re-enable it. A second signal never cuts a stop short.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>

#include "lindelta/can/bus.hpp"
#include "lindelta/canopen/cia402.hpp"
#include "lindelta/canopen/homing.hpp"
#include "lindelta/controller/cycle_record.hpp"
#include "lindelta/controller/lifecycle_config.hpp"

namespace lindelta::controller {

enum class LifecycleState : std::uint8_t {
  Unconfigured,  // nothing sent to the drives yet (bring-up and configuration run here)
  Configured,    // drives configured and operational, power off; positions read, motion planned here
  Ready,         // the motion is planned and checked; power still off
  Enabling,      // walking every drive to Operation enabled, holding position
  Moving,        // following the motion
  Stopping,      // bringing every drive to a confirmed standstill
  Disabling,     // power off: Shutdown or Disable voltage, as configured
  Released,      // end: every drive at standstill and in its final state
  Faulted,       // end: a drive in fault or out of reach, or a stop step timed out
  Aborted,       // end: the run ended before any drive was enabled
  Homing,        // finding the drives' references (CiA 402 homing); then Configured again
};
const char* to_string(LifecycleState s) noexcept;
// True for Released, Faulted and Aborted.
bool is_final(LifecycleState s) noexcept;

// Why a run stopped (or never moved).
enum class Cause : std::uint8_t {
  None,
  Completed,       // the motion ran to its end
  Operator,        // a signal (SIGINT, SIGTERM, SIGHUP, SIGQUIT) or an in-process request
  DriveFault,      // a drive in Fault / Fault reaction active
  Emcy,            // an emergency message
  HeartbeatLost,   // no heartbeat within the consumer time
  PdoTimeout,      // no TPDO for pdo_timeout_cycles (a silent drive)
  Malformed,       // a frame of the wrong length (e.g. a short TPDO)
  Rebooted,        // boot-up or a non-operational NMT state while running
  Overspeed,       // a measured slider speed above the supervision limit
  FollowingError,  // the drive's (CSP, statusword bit 13) or the controller's (CST)
  NotFollowing,    // statusword bit 12 clear while enabled
  BusOff,          // CAN controller bus-off
  Workspace,       // the measured state left the workspace (FK, travel, singular)
  ControlLaw,      // the reference or the control law could not be evaluated
  Plant,           // the simulated robot failed
  Logger,          // the record could not be written (disk full, I/O error)
  Timeout,         // a transition did not complete in time
  Refused,         // the motion or the start state failed a check before moving
  BringUp,         // the bus or a drive failed during bring-up / configuration
  Homing,          // a drive's homing failed (bit 13, a timeout, its set-up, no home within the rail)
  ReferenceLost,   // a position that can no longer be trusted (reboot, power stage, encoder EMCY, a jump)
};
const char* to_string(Cause c) noexcept;
// Anything but None, Completed and Operator: something went wrong.
constexpr bool is_fault(Cause c) noexcept { return c != Cause::None && c != Cause::Completed && c != Cause::Operator; }

// The goal the lifecycle sets for each drive every cycle: canopen::Cia402Goal
// (Shutdown, DisableVoltage, Enabled, QuickStop).
using DriveGoal = canopen::Cia402Goal;

// A fault (or stop request) as the cycle saw it.
struct Event {
  Cause cause = Cause::None;
  int node = 0;           // CANopen node id; 0 when not one drive's
  const char* text = "";  // what happened, in words (copied by the lifecycle)
};

// The steps of Homing (above).
enum class HomingStep : std::uint8_t { Preparing, Enabling, Running, Settling, PoweringOff, Restoring };
const char* to_string(HomingStep s) noexcept;

struct DriveView {
  canopen::Cia402State state = canopen::Cia402State::Unknown;
  bool fresh = false;  // a TPDO arrived this cycle
  double speed = 0;    // |slider velocity estimate| [m/s]
  canopen::HomingPhase homing = canopen::HomingPhase::Idle;  // the master's homing of it
  bool homing_restored = false;  // its homing is Done with the run's mode confirmed
};

// What one cycle observed, for update().
struct Observation {
  std::uint64_t cycle = 0;
  can::Nanos now{0};
  std::array<DriveView, kAxes> drive{};
  bool feedback = false;     // every drive has sent a TPDO since start
  Event fault;               // the first fault seen this cycle (cause None: none)
  int signal = 0;            // nonzero: an operator stop was requested (the first signal's number, or -1)
  int signals = 0;           // how many stop requests have arrived so far
  bool motion_done = false;  // the motion and its final dwell are over
  Segment segment = Segment::Hold;  // where in the motion this cycle is (for the outcome)
};

struct Decision {
  std::array<DriveGoal, kAxes> goal{DriveGoal::DisableVoltage, DriveGoal::DisableVoltage, DriveGoal::DisableVoltage};
  bool follow = false;  // compute and send setpoints this cycle
  std::array<bool, kAxes> home{};  // Homing: give this drive its start (bit 4) now
};

// Why the run ended, as first seen.
struct Outcome {
  Cause cause = Cause::None;
  int node = 0;
  LifecycleState state = LifecycleState::Unconfigured;  // the lifecycle state it was seen in
  Segment segment = Segment::Hold;                      // and the segment of the motion
  bool moving = false;                                  // seen while Moving (segment is meaningful)
  std::uint64_t cycle = 0;
  int signal = 0;           // the operator's signal, if any
  int later_signals = 0;    // further signals while stopping (ignored: the stop runs to its end)
  char text[256] = {};
};

// Per drive, how its stop went.
struct DriveStop {
  int node = 0;
  bool ever_enabled = false;           // reported Operation enabled at some point
  std::uint64_t stop_cycle = 0;        // first cycle with the stop goal (0: no stop was needed)
  std::uint64_t standstill_cycle = 0;  // confirmed standstill (0: not reached)
  std::uint64_t final_cycle = 0;       // first cycle in the final state (0: not reached)
  double stop_speed = 0;               // speed estimate when the stop began [m/s]
  double peak_speed = 0;               // highest speed estimate while stopping [m/s]
  canopen::Cia402State final_state = canopen::Cia402State::Unknown;  // last state reported
  bool reachable = true;               // sent TPDOs until the end
  int still_cycles = 0;                // consecutive cycles at rest (internal)
  int silent_cycles = 0;               // consecutive cycles without a TPDO (internal)
  bool standstill() const noexcept { return standstill_cycle != 0; }
};

// One transition, as logged.
struct Transition {
  LifecycleState from = LifecycleState::Unconfigured, to = LifecycleState::Unconfigured;
  std::uint64_t cycle = 0;  // the cycle it happened in (0: before the cycle ran)
  can::Nanos at{0};         // bus time
  bool timed_out = false;   // `from` ended by its timeout
  Cause cause = Cause::None;
};

class Lifecycle {
 public:
  // The newest transitions kept (a resident controller makes many).
  static constexpr std::size_t max_transitions = 32;

  // `nodes`: the CANopen node id of each drive; `period`: the cycle period [s].
  Lifecycle(const LifecycleConfig& config, double period, const std::array<int, kAxes>& nodes) noexcept;

  // Set-up transitions; false (and no change) if not allowed in this state.
  bool configured(can::Nanos at) noexcept;                     // Unconfigured → Configured
  // Configured (feedback settled) → Homing, for the drives in `axes` (at least one).
  bool home(const std::array<bool, kAxes>& axes, can::Nanos at) noexcept;
  bool ready(can::Nanos at) noexcept;                          // Configured → Ready
  bool enable(can::Nanos at) noexcept;                         // Ready → Enabling
  // Ends a run that never enabled a drive (→ Aborted); false once Enabling.
  bool abort(const Event& why, can::Nanos at, int signal = 0) noexcept;
  // From a final state back to Configured, to be enabled again: the outcome and
  // the drives' stop records are cleared, feedback must settle again. The
  // caller has reset the drives' faults first (a drive still in Fault aborts
  // at once on the next update).
  bool rearm(can::Nanos at) noexcept;

  // One cycle: the goals and whether to follow. Drives the cyclic transitions.
  const Decision& update(const Observation& o) noexcept;

  LifecycleState state() const noexcept { return state_; }
  bool finished() const noexcept { return is_final(state_); }
  // The state follows setpoints (Moving, or Stopping at the end of a completed motion).
  bool following() const noexcept { return state_ == LifecycleState::Moving || (state_ == LifecycleState::Stopping && holding_); }
  // Fresh feedback from every drive for settle_time (in Configured).
  bool settled() const noexcept { return settled_; }
  std::uint64_t entered_cycle() const noexcept { return entered_cycle_; }  // cycle the current state began
  std::uint64_t stop_cycle() const noexcept { return stop_cycle_; }        // 0: no stop began
  bool quick_stop() const noexcept { return stop_cycle_ != 0 && !holding_; }
  const Outcome& outcome() const noexcept { return outcome_; }
  const std::array<DriveStop, kAxes>& drives() const noexcept { return drives_; }
  // The kept transitions, oldest first: transition(0) .. transition(transition_count() - 1).
  int transition_count() const noexcept { return static_cast<int>(std::min<std::uint64_t>(log_count_, max_transitions)); }
  const Transition& transition(int k) const noexcept;
  std::uint64_t transitions_total() const noexcept { return log_count_; }
  double period() const noexcept { return period_; }
  const LifecycleConfig& config() const noexcept { return cfg_; }
  // Homing: the step, the drives taken part, and whether the last homing came
  // back to Configured (every drive referenced, the run's mode restored).
  HomingStep homing_step() const noexcept { return homing_step_; }
  const std::array<bool, kAxes>& homing_axes() const noexcept { return homing_axes_; }
  bool homed() const noexcept { return homed_; }

 private:
  void go(LifecycleState to, std::uint64_t cycle, can::Nanos at, bool timed_out = false) noexcept;
  void note(const Event& e, const Observation& o) noexcept;  // the first cause wins
  void explain(const Event& e) noexcept;  // ... unless a drive's silence turns out to be a reboot
  void begin_stop(const Observation& o, bool holding, bool timed_out = false) noexcept;
  // An operator signal or a fault: noted as the cause, and the quick stop begins.
  bool quick_stop_on_signal_or_fault(const Observation& o) noexcept;
  void stopping(const Observation& o) noexcept;
  void disabling(const Observation& o) noexcept;
  void finish(const Observation& o, bool timed_out) noexcept;
  void standstill_timed_out(const Observation& o) noexcept;
  void settle(const Observation& o, bool all_fresh) noexcept;
  void enabling(const Observation& o) noexcept;
  bool elapsed(const Observation& o, double seconds) const noexcept;
  // lifecycle_homing.cpp
  void homing(const Observation& o) noexcept;
  bool homing_interrupted(const Observation& o) noexcept;
  void homing_next(HomingStep s, const Observation& o) noexcept;
  void homing_running(const Observation& o) noexcept;
  bool homing_settled(const Observation& o) noexcept;
  void homing_timeout(const Observation& o, const char* what, double seconds, bool stop) noexcept;

  LifecycleConfig cfg_;
  double period_;
  LifecycleState state_ = LifecycleState::Unconfigured;
  std::uint64_t entered_cycle_ = 0, stop_cycle_ = 0, standstill_cycle_ = 0, last_cycle_ = 0;
  int fresh_cycles_ = 0;
  bool settled_ = false, holding_ = false, standstill_timed_out_ = false;
  Decision decision_;
  Outcome outcome_;
  std::array<DriveStop, kAxes> drives_{};
  std::array<Transition, max_transitions> log_{};
  std::uint64_t log_count_ = 0;
  HomingStep homing_step_ = HomingStep::Preparing;
  std::uint64_t homing_step_cycle_ = 0;
  std::array<bool, kAxes> homing_axes_{};
  std::array<int, kAxes> still_{};
  bool homed_ = false;
};

}  // namespace lindelta::controller
