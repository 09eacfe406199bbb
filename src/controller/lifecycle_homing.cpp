// The lifecycle's Homing state, step by step (lifecycle.hpp): which goal each
// drive gets, when the drives get their start, and when homing is over.
// Drives that take no part stay with their power stage off throughout.
#include <cstdio>

#include "lindelta/controller/lifecycle.hpp"

namespace lindelta::controller {

using canopen::Cia402State;
using canopen::HomingPhase;

namespace {
DriveGoal goal_of(FinalState f) noexcept { return f == FinalState::Shutdown ? DriveGoal::Shutdown : DriveGoal::DisableVoltage; }
Cia402State final_of(FinalState f) noexcept {
  return f == FinalState::Shutdown ? Cia402State::ReadyToSwitchOn : Cia402State::SwitchOnDisabled;
}
}  // namespace

const char* to_string(HomingStep s) noexcept {
  switch (s) {
    case HomingStep::Preparing: return "preparing (mode 6, method, speeds, offset by SDO)";
    case HomingStep::Enabling: return "enabling";
    case HomingStep::Running: return "running";
    case HomingStep::Settling: return "settling (standstill)";
    case HomingStep::PoweringOff: return "powering off";
    case HomingStep::Restoring: return "restoring the run's mode";
  }
  return "?";
}

void Lifecycle::homing_next(HomingStep s, const Observation& o) noexcept {
  homing_step_ = s;
  homing_step_cycle_ = o.cycle;
  still_.fill(0);
}

// A signal or a fault: with every drive's power off (preparing, restoring)
// the homing just ends; with one powered it is the quick stop of a run.
bool Lifecycle::homing_interrupted(const Observation& o) noexcept {
  if (!o.signal && o.fault.cause == Cause::None) return false;
  const bool off = homing_step_ == HomingStep::Preparing || homing_step_ == HomingStep::Restoring;
  if (!off) return quick_stop_on_signal_or_fault(o);
  if (o.signal) {
    outcome_.signal = o.signal;
    note(Event{Cause::Operator, 0, "stopped by the operator during homing"}, o);
  } else {
    note(o.fault, o);
  }
  const bool any_enabled = drives_[0].ever_enabled || drives_[1].ever_enabled || drives_[2].ever_enabled;
  go(!any_enabled ? LifecycleState::Aborted : o.signal ? LifecycleState::Released : LifecycleState::Faulted, o.cycle, o.now);
  return true;
}

void Lifecycle::homing_timeout(const Observation& o, const char* what, double seconds, bool stop) noexcept {
  std::size_t k = 0;
  char text[192];
  std::snprintf(text, sizeof text, "homing: %s not done within %.3g s", what, seconds);
  for (; k < kAxes; ++k)
    if (homing_axes_[k] && !(o.drive[k].fresh && o.drive[k].state == Cia402State::OperationEnabled)) break;
  if (k == kAxes) k = 0;
  note(Event{Cause::Timeout, drives_[k].node, text}, o);
  if (stop) begin_stop(o, false, true);
  else go(LifecycleState::Faulted, o.cycle, o.now, true);
}

// The start: all drives in the same cycle, or the next in home_order once the one before it has attained.
void Lifecycle::homing_running(const Observation& o) noexcept {
  bool all = true;
  for (std::size_t i = 0; i < kAxes; ++i) all = all && (!homing_axes_[i] || o.drive[i].homing == HomingPhase::Attained);
  if (all) return homing_next(HomingStep::Settling, o);
  if (cfg_.home_together) {
    for (std::size_t i = 0; i < kAxes; ++i) decision_.home[i] = homing_axes_[i];
    return;
  }
  for (const int a : cfg_.home_order) {
    const auto i = static_cast<std::size_t>(a);
    if (i >= kAxes || !homing_axes_[i] || o.drive[i].homing == HomingPhase::Attained) continue;
    decision_.home[i] = true;
    return;
  }
}

// Standstill as a stop confirms it: fresh TPDOs, Operation enabled, slower than standstill_velocity.
bool Lifecycle::homing_settled(const Observation& o) noexcept {
  bool all = true;
  for (std::size_t i = 0; i < kAxes; ++i) {
    if (!homing_axes_[i]) continue;
    const DriveView& v = o.drive[i];
    const bool still = v.fresh && v.state == Cia402State::OperationEnabled && v.speed < cfg_.standstill_velocity;
    still_[i] = still ? still_[i] + 1 : 0;
    all = all && still_[i] >= cfg_.standstill_cycles;
  }
  return all;
}

void Lifecycle::homing(const Observation& o) noexcept {
  if (homing_interrupted(o)) return;
  const double in_step = static_cast<double>(o.cycle - homing_step_cycle_) * period_;
  const bool powered = homing_step_ == HomingStep::Enabling || homing_step_ == HomingStep::Running ||
                       homing_step_ == HomingStep::Settling;
  for (std::size_t i = 0; i < kAxes; ++i)
    decision_.goal[i] = homing_axes_[i] && powered ? DriveGoal::Enabled
                        : in_fault(o.drive[i].state) ? DriveGoal::DisableVoltage : goal_of(cfg_.final_state);
  switch (homing_step_) {
    case HomingStep::Preparing: {
      bool ready = true;
      for (std::size_t i = 0; i < kAxes; ++i) ready = ready && (!homing_axes_[i] || o.drive[i].homing == HomingPhase::Ready);
      if (ready) homing_next(HomingStep::Enabling, o);
      return;
    }
    case HomingStep::Enabling: {
      bool on = true;
      for (std::size_t i = 0; i < kAxes; ++i)
        on = on && (!homing_axes_[i] || (o.drive[i].fresh && o.drive[i].state == Cia402State::OperationEnabled));
      if (on) {
        homing_next(HomingStep::Running, o);
        homing_running(o);
      } else if (in_step >= cfg_.enable_timeout) {
        homing_timeout(o, "Operation enabled", cfg_.enable_timeout, true);
      }
      return;
    }
    case HomingStep::Running:
      return homing_running(o);  // each drive's own timeout is the master's (homing.timeout)
    case HomingStep::Settling:
      if (homing_settled(o)) homing_next(HomingStep::PoweringOff, o);
      else if (in_step >= cfg_.standstill_timeout) homing_timeout(o, "standstill", cfg_.standstill_timeout, true);
      return;
    case HomingStep::PoweringOff: {
      bool off = true;
      for (std::size_t i = 0; i < kAxes; ++i)
        off = off && (!homing_axes_[i] || (o.drive[i].fresh && o.drive[i].state == final_of(cfg_.final_state)));
      if (off) homing_next(HomingStep::Restoring, o);
      else if (in_step >= cfg_.disable_timeout) homing_timeout(o, "power off", cfg_.disable_timeout, false);
      return;
    }
    case HomingStep::Restoring: {
      bool done = true, restored = true;
      for (std::size_t i = 0; i < kAxes; ++i) {
        if (!homing_axes_[i]) continue;
        done = done && o.drive[i].homing == HomingPhase::Done;
        restored = restored && o.drive[i].homing_restored;
      }
      if (!done) return;
      if (!restored) {
        note(Event{Cause::Homing, 0, "homing: the run's mode was not confirmed afterwards (0x6061)"}, o);
        return go(LifecycleState::Faulted, o.cycle, o.now);
      }
      homed_ = true;
      settled_ = false;
      fresh_cycles_ = 0;
      return go(LifecycleState::Configured, o.cycle, o.now);
    }
  }
}

}  // namespace lindelta::controller
