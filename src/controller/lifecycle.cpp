#include "lindelta/controller/lifecycle.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lindelta::controller {

using canopen::Cia402State;

const char* to_string(LifecycleState s) noexcept {
  switch (s) {
    case LifecycleState::Unconfigured: return "unconfigured";
    case LifecycleState::Configured: return "configured";
    case LifecycleState::Ready: return "ready";
    case LifecycleState::Enabling: return "enabling";
    case LifecycleState::Moving: return "moving";
    case LifecycleState::Stopping: return "stopping";
    case LifecycleState::Disabling: return "disabling";
    case LifecycleState::Released: return "released";
    case LifecycleState::Faulted: return "faulted";
    case LifecycleState::Aborted: return "aborted";
    case LifecycleState::Homing: return "homing";
  }
  return "?";
}

bool is_final(LifecycleState s) noexcept {
  return s == LifecycleState::Released || s == LifecycleState::Faulted || s == LifecycleState::Aborted;
}

const char* to_string(Cause c) noexcept {
  switch (c) {
    case Cause::None: return "none";
    case Cause::Completed: return "completed";
    case Cause::Operator: return "operator stop";
    case Cause::DriveFault: return "drive fault";
    case Cause::Emcy: return "EMCY";
    case Cause::HeartbeatLost: return "heartbeat lost";
    case Cause::PdoTimeout: return "no TPDO";
    case Cause::Malformed: return "malformed frame";
    case Cause::Rebooted: return "drive rebooted";
    case Cause::Overspeed: return "overspeed";
    case Cause::FollowingError: return "following error";
    case Cause::NotFollowing: return "drive not following";
    case Cause::BusOff: return "bus-off";
    case Cause::Workspace: return "measured state out of the workspace";
    case Cause::ControlLaw: return "control law";
    case Cause::Plant: return "simulated robot";
    case Cause::Logger: return "record not written";
    case Cause::Timeout: return "timeout";
    case Cause::Refused: return "refused";
    case Cause::BringUp: return "bring-up";
    case Cause::Homing: return "homing failed";
    case Cause::ReferenceLost: return "reference lost";
  }
  return "?";
}

namespace {


// States in which a quick-stopped drive produces no motion of its own: the
// quick stop itself (option codes 5..8 stay there), where option codes 1..4
// and a disable take it, or Fault (its fault reaction is over).
bool at_rest_after_quick_stop(Cia402State s) noexcept {
  return s == Cia402State::QuickStopActive || s == Cia402State::SwitchOnDisabled ||
         s == Cia402State::ReadyToSwitchOn || s == Cia402State::SwitchedOn || s == Cia402State::Fault;
}

Cia402State final_of(FinalState f) noexcept {
  return f == FinalState::Shutdown ? Cia402State::ReadyToSwitchOn : Cia402State::SwitchOnDisabled;
}

DriveGoal goal_of(FinalState f) noexcept { return f == FinalState::Shutdown ? DriveGoal::Shutdown : DriveGoal::DisableVoltage; }

}  // namespace

Lifecycle::Lifecycle(const LifecycleConfig& config, double period, const std::array<int, kAxes>& nodes) noexcept
    : cfg_(config), period_(period) {
  for (std::size_t i = 0; i < kAxes; ++i) drives_[i].node = nodes[i];
}

void Lifecycle::go(LifecycleState to, std::uint64_t cycle, can::Nanos at, bool timed_out) noexcept {
  log_[log_count_ % max_transitions] = Transition{state_, to, cycle, at, timed_out, outcome_.cause};
  ++log_count_;
  state_ = to;
  entered_cycle_ = cycle;
}

const Transition& Lifecycle::transition(int k) const noexcept {
  const std::uint64_t first = log_count_ <= max_transitions ? 0 : log_count_ % max_transitions;
  return log_[(first + static_cast<std::uint64_t>(k)) % max_transitions];
}

bool Lifecycle::elapsed(const Observation& o, double seconds) const noexcept {
  return static_cast<double>(o.cycle - entered_cycle_) * period_ >= seconds - 1e-12;
}

void Lifecycle::note(const Event& e, const Observation& o) noexcept {
  // The first cause wins; a completed motion gives way to what went wrong after it.
  if (outcome_.cause != Cause::None && outcome_.cause != Cause::Completed) return;
  outcome_.cause = e.cause;
  outcome_.node = e.node;
  outcome_.state = state_;
  outcome_.segment = o.segment;
  outcome_.moving = state_ == LifecycleState::Moving || (state_ == LifecycleState::Stopping && holding_);
  outcome_.cycle = o.cycle;
  std::snprintf(outcome_.text, sizeof outcome_.text, "%s", e.text ? e.text : "");
}

// A drive that fell silent (no TPDO, no heartbeat) and then lost its
// reference by a boot-up: the reboot silenced it, and the lost reference is
// what the operator must act on. It replaces the cause, not where it was seen.
void Lifecycle::explain(const Event& e) noexcept {
  const bool silence = outcome_.cause == Cause::PdoTimeout || outcome_.cause == Cause::HeartbeatLost;
  if (!silence || e.cause != Cause::ReferenceLost || e.node != outcome_.node) return;
  outcome_.cause = e.cause;
  std::snprintf(outcome_.text, sizeof outcome_.text, "%s", e.text ? e.text : "");
}

bool Lifecycle::configured(can::Nanos at) noexcept {
  if (state_ != LifecycleState::Unconfigured) return false;
  go(LifecycleState::Configured, 0, at);
  return true;
}

bool Lifecycle::home(const std::array<bool, kAxes>& axes, can::Nanos at) noexcept {
  if (state_ != LifecycleState::Configured || !settled_) return false;
  if (!(axes[0] || axes[1] || axes[2])) return false;
  homing_axes_ = axes;
  homing_step_ = HomingStep::Preparing;
  homing_step_cycle_ = last_cycle_;
  still_.fill(0);
  homed_ = false;
  go(LifecycleState::Homing, last_cycle_, at);
  return true;
}

bool Lifecycle::ready(can::Nanos at) noexcept {
  if (state_ != LifecycleState::Configured || !settled_) return false;
  go(LifecycleState::Ready, last_cycle_, at);
  return true;
}

bool Lifecycle::enable(can::Nanos at) noexcept {
  if (state_ != LifecycleState::Ready) return false;
  go(LifecycleState::Enabling, last_cycle_, at);
  return true;
}

bool Lifecycle::abort(const Event& why, can::Nanos at, int signal) noexcept {
  if (state_ != LifecycleState::Unconfigured && state_ != LifecycleState::Configured && state_ != LifecycleState::Ready)
    return false;
  Observation o;
  o.cycle = last_cycle_;
  o.now = at;
  note(why, o);
  if (signal && !outcome_.signal) outcome_.signal = signal;
  go(LifecycleState::Aborted, last_cycle_, at);
  return true;
}

bool Lifecycle::rearm(can::Nanos at) noexcept {
  if (!finished()) return false;
  outcome_ = Outcome{};
  for (DriveStop& d : drives_) d = DriveStop{.node = d.node};
  stop_cycle_ = standstill_cycle_ = 0;
  holding_ = standstill_timed_out_ = settled_ = false;
  fresh_cycles_ = 0;
  go(LifecycleState::Configured, last_cycle_, at);
  return true;
}

void Lifecycle::begin_stop(const Observation& o, bool holding, bool timed_out) noexcept {
  holding_ = holding;
  stop_cycle_ = o.cycle;
  for (std::size_t i = 0; i < kAxes; ++i) {
    DriveStop& d = drives_[i];
    d.stop_cycle = o.cycle;
    d.stop_speed = o.drive[i].speed;
    d.peak_speed = o.drive[i].speed;
    d.standstill_cycle = 0;
    d.still_cycles = 0;
  }
  if (state_ != LifecycleState::Stopping) go(LifecycleState::Stopping, o.cycle, o.now, timed_out);
  else entered_cycle_ = o.cycle;  // a hold turned into a quick stop: its timeout starts now
  stopping(o);
}

bool Lifecycle::quick_stop_on_signal_or_fault(const Observation& o) noexcept {
  if (o.signal) {
    outcome_.signal = o.signal;
    note(Event{Cause::Operator, 0, "stopped by the operator"}, o);
  } else if (o.fault.cause != Cause::None) {
    note(o.fault, o);
  } else {
    return false;
  }
  begin_stop(o, false);
  return true;
}

void Lifecycle::stopping(const Observation& o) noexcept {
  // While holding the final pose, a fault or a signal turns the stop into a quick stop.
  if (holding_ && quick_stop_on_signal_or_fault(o)) return;
  bool all = true;
  for (std::size_t i = 0; i < kAxes; ++i) {
    const DriveView& v = o.drive[i];
    DriveStop& d = drives_[i];
    decision_.goal[i] = holding_ ? DriveGoal::Enabled : in_fault(v.state) ? DriveGoal::DisableVoltage : DriveGoal::QuickStop;
    if (v.fresh) d.peak_speed = std::max(d.peak_speed, v.speed);
    const bool rest_state = holding_ ? v.state == Cia402State::OperationEnabled : at_rest_after_quick_stop(v.state);
    // A NaN speed is never "below the threshold".
    d.still_cycles = (v.fresh && rest_state && v.speed < cfg_.standstill_velocity) ? d.still_cycles + 1 : 0;
    if (!d.standstill() && d.still_cycles >= cfg_.standstill_cycles) d.standstill_cycle = o.cycle;
    all = all && d.standstill();
  }
  decision_.follow = holding_;
  if (all) {
    standstill_cycle_ = o.cycle;
    go(LifecycleState::Disabling, o.cycle, o.now);
    disabling(o);
  } else if (elapsed(o, cfg_.standstill_timeout)) {
    standstill_timed_out(o);
  }
}

// A hold that does not settle is a fault: quick stop. A quick stop that does
// not reach standstill is one too: the power goes off anyway (the drive's
// holding brake then stops the slider, as a safe stop 1 ends in safe torque
// off), and the cause says so even if the stop was the operator's or the end
// of a completed motion.
void Lifecycle::standstill_timed_out(const Observation& o) noexcept {
  std::size_t k = 0;
  while (k + 1 < kAxes && drives_[k].standstill()) ++k;
  char text[192];
  const bool benign = !is_fault(outcome_.cause);
  if (holding_) {
    std::snprintf(text, sizeof text, "node %d did not settle at the final pose within %.3g s (%.3g mm/s): quick stop",
                  drives_[k].node, cfg_.standstill_timeout, o.drive[k].speed * 1e3);
    note(Event{Cause::Timeout, drives_[k].node, text}, o);
    begin_stop(o, false, true);
    return;
  }
  std::snprintf(text, sizeof text,
                "node %d: standstill not confirmed within %.3g s of the quick stop (%.3g mm/s, %s): power taken off, "
                "the holding brake stops the axis",
                drives_[k].node, cfg_.standstill_timeout, o.drive[k].speed * 1e3, canopen::to_string(o.drive[k].state));
  if (benign) {  // worse than what began the stop: it becomes the cause
    const int signal = outcome_.signal, later = outcome_.later_signals;
    outcome_.cause = Cause::None;
    note(Event{Cause::Timeout, drives_[k].node, text}, o);
    outcome_.signal = signal;
    outcome_.later_signals = later;
  }
  standstill_timed_out_ = true;
  go(LifecycleState::Disabling, o.cycle, o.now, true);
  disabling(o);
}

void Lifecycle::disabling(const Observation& o) noexcept {
  decision_.follow = false;
  const Cia402State want = final_of(cfg_.final_state);
  bool all = true;
  for (std::size_t i = 0; i < kAxes; ++i) {
    const DriveView& v = o.drive[i];
    DriveStop& d = drives_[i];
    decision_.goal[i] = in_fault(v.state) ? DriveGoal::DisableVoltage : goal_of(cfg_.final_state);
    if (!d.final_cycle && v.fresh && (v.state == want || v.state == Cia402State::Fault)) d.final_cycle = o.cycle;
    all = all && d.final_cycle;
  }
  if (all) finish(o, false);
  else if (elapsed(o, cfg_.disable_timeout)) finish(o, true);
}

void Lifecycle::finish(const Observation& o, bool timed_out) noexcept {
  bool clean = !timed_out && !standstill_timed_out_;
  for (const DriveStop& d : drives_)
    clean = clean && d.reachable && d.standstill() && d.final_state != Cia402State::Fault;
  go(clean ? LifecycleState::Released : LifecycleState::Faulted, o.cycle, o.now, timed_out);
}

// Configured: the start positions count once every drive has sent fresh
// TPDOs for settle_time; none within feedback_timeout ends the run.
void Lifecycle::settle(const Observation& o, bool all_fresh) noexcept {
  fresh_cycles_ = (o.feedback && all_fresh) ? fresh_cycles_ + 1 : 0;
  settled_ = fresh_cycles_ >= std::max(1, static_cast<int>(std::lround(cfg_.settle_time / period_)));
  if (settled_ || !elapsed(o, cfg_.feedback_timeout + cfg_.settle_time)) return;
  char text[160];
  int node = 0;
  for (std::size_t i = 0; i < kAxes && !node; ++i)
    if (!o.drive[i].fresh) node = drives_[i].node;
  std::snprintf(text, sizeof text, "no TPDO from node %d within %.3g s of start: check PDO mapping and wiring", node,
                cfg_.feedback_timeout);
  note(Event{Cause::BringUp, node, text}, o);
  go(LifecycleState::Aborted, o.cycle, o.now, true);
}

void Lifecycle::enabling(const Observation& o) noexcept {
  if (quick_stop_on_signal_or_fault(o)) return;
  bool all_enabled = true;
  for (const DriveView& v : o.drive) all_enabled = all_enabled && v.fresh && v.state == Cia402State::OperationEnabled;
  if (all_enabled) {
    go(LifecycleState::Moving, o.cycle, o.now);
    decision_.goal.fill(DriveGoal::Enabled);
    decision_.follow = true;
  } else if (elapsed(o, cfg_.enable_timeout)) {
    char text[160];
    std::size_t k = 0;
    while (k + 1 < kAxes && o.drive[k].fresh && o.drive[k].state == Cia402State::OperationEnabled) ++k;
    std::snprintf(text, sizeof text, "node %d did not reach Operation enabled within %.3g s (%s)", drives_[k].node,
                  cfg_.enable_timeout, canopen::to_string(o.drive[k].state));
    note(Event{Cause::Timeout, drives_[k].node, text}, o);
    begin_stop(o, false, true);
  } else {
    decision_.goal.fill(DriveGoal::Enabled);
  }
}

const Decision& Lifecycle::update(const Observation& o) noexcept {
  last_cycle_ = o.cycle;
  bool all_fresh = true;
  for (std::size_t i = 0; i < kAxes; ++i) {
    const DriveView& v = o.drive[i];
    DriveStop& d = drives_[i];
    if (v.fresh) d.final_state = v.state;
    d.ever_enabled = d.ever_enabled || (v.fresh && v.state == Cia402State::OperationEnabled);
    all_fresh = all_fresh && v.fresh;
    // Out of reach: no TPDO for as long as a stop may take to be confirmed.
    d.silent_cycles = v.fresh ? 0 : d.silent_cycles + 1;
    d.reachable = d.silent_cycles <= cfg_.standstill_cycles;
  }
  if (o.signals > 0 && stop_cycle_ != 0) {
    // Signals after the one that began the stop (or during a fault stop) are noted, never obeyed.
    const int first = outcome_.cause == Cause::Operator ? 1 : 0;
    outcome_.later_signals = std::max(outcome_.later_signals, o.signals - first);
  }
  explain(o.fault);
  decision_.follow = false;
  decision_.goal.fill(DriveGoal::DisableVoltage);

  switch (state_) {
    case LifecycleState::Unconfigured:
    case LifecycleState::Configured:
    case LifecycleState::Ready:
      if (o.signal) abort(Event{Cause::Operator, 0, "stopped by the operator before motion"}, o.now, o.signal);
      else if (o.fault.cause != Cause::None) abort(o.fault, o.now);
      else if (state_ == LifecycleState::Configured && !settled_) settle(o, all_fresh);
      break;
    case LifecycleState::Enabling:
      enabling(o);
      break;
    case LifecycleState::Moving:
      if (quick_stop_on_signal_or_fault(o)) break;
      if (o.motion_done) {
        note(Event{Cause::Completed, 0, "completed"}, o);
        begin_stop(o, true);
      } else {
        decision_.goal.fill(DriveGoal::Enabled);
        decision_.follow = true;
      }
      break;
    case LifecycleState::Stopping:
      stopping(o);
      break;
    case LifecycleState::Disabling:
      disabling(o);
      break;
    case LifecycleState::Homing:
      homing(o);
      break;
    case LifecycleState::Aborted:
      break;  // nothing was enabled: stay disabled
    case LifecycleState::Released:
    case LifecycleState::Faulted:
      for (std::size_t i = 0; i < kAxes; ++i)
        decision_.goal[i] = in_fault(o.drive[i].state) ? DriveGoal::DisableVoltage : goal_of(cfg_.final_state);
      break;
  }
  return decision_;
}

}  // namespace lindelta::controller
