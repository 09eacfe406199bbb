// What leaves the cycle after each update: the group state (and its
// changes), the target's events stamped with where the platform was
// measured, faults, the snapshot and the record row.
#include <cmath>
#include <cstdio>

#include "lindelta/cell/cycle.hpp"

namespace lindelta::cell {

using controller::Cause;
using controller::LifecycleState;

GroupState Cycle::derive() const noexcept {
  if (faulted_) return GroupState::ErrorStop;
  switch (ctl_.state()) {
    case LifecycleState::Moving:
      if (target_.stopping() || disable_req_) return GroupState::Stopping;
      return target_.running() || target_.jogging() ? GroupState::Moving : GroupState::Standby;
    case LifecycleState::Stopping:
    case LifecycleState::Disabling: return GroupState::Stopping;
    case LifecycleState::Homing: return GroupState::Homing;
    default: return GroupState::Disabled;
  }
}

void Cycle::push_event(CellEvent& e) noexcept {
  e.t = now_s_;
  e.cycle = ctl_.cycles();  // the same count as this cycle's snapshot
  static_cast<void>(events_.try_push(e));  // a full ring counts the loss (events_dropped)
}

void Cycle::change_state(GroupState next) noexcept {
  if (next == state_) return;
  CellEvent e;
  e.kind = EventKind::State;
  e.previous = state_;
  e.state = next;
  e.cause = cause_;
  e.mode = next != GroupState::Moving ? 0 : target_.jogging() ? 2 : 1;
  state_ = next;
  push_event(e);
}

// The first fault's cause, once, as the lifecycle kept it.
void Cycle::fault_event() noexcept {
  const controller::Outcome& o = ctl_.lifecycle().outcome();
  CellEvent e;
  e.kind = EventKind::Fault;
  e.state = state_;
  e.node = o.node;
  e.cause = controller::to_string(o.cause);
  for (std::size_t i = 0; i < ctl_.master().size(); ++i)
    if (ctl_.master().drive(i).node() == o.node) e.code = ctl_.master().drive(i).last_emcy().code;
  std::snprintf(e.text, sizeof e.text, "%s", o.text[0] ? o.text : ctl_.cycle_state().reason);
  push_event(e);
}

void Cycle::after_update() noexcept {
  const bool fault = controller::is_fault(ctl_.lifecycle().outcome().cause);
  bool ok = false;
  const Vec3 here = measured_pose(ok);
  for (int k = 0; k < target_.events(); ++k) {
    CellEvent& e = target_.event(k);
    if (e.kind == EventKind::Done && e.outcome != Outcome::Cancelled) e.at = here;
    push_event(e);
  }
  target_.clear_events();
  if (fault && !faulted_) {
    faulted_ = true;
    enable_req_ = disable_req_ = false;
    cause_ = controller::to_string(ctl_.lifecycle().outcome().cause);
    change_state(GroupState::ErrorStop);
    fault_event();
    target_.clear(Outcome::Faulted, here, epoch_);
    for (int k = 0; k < target_.events(); ++k) push_event(target_.event(k));
    target_.clear_events();
  } else if (!fault && faulted_) {
    faulted_ = false;  // reset: re-armed
    reset_req_ = false;
    cause_ = "reset";
  }
  const GroupState next = derive();
  if (next != state_) {
    if (next == GroupState::Disabled && state_ == GroupState::Stopping) disable_req_ = false;
    if (state_ == GroupState::Stopping && next == GroupState::Standby) cause_ = "stopped";
    else if (next == GroupState::Standby && state_ == GroupState::Disabled) cause_ = "enable";
    else if (next == GroupState::Moving) cause_ = target_.jogging() ? "jog" : "job";
    else if (next == GroupState::Standby) cause_ = "idle";
    else if (next == GroupState::Stopping) cause_ = disable_req_ ? "disable" : "stop";
    else if (next == GroupState::Disabled) cause_ = faulted_ ? "reset" : state_ == GroupState::ErrorStop ? "reset" : "disable";
    change_state(next);
  }
}

void Cycle::publish(std::int64_t latency_ns) noexcept {
  const controller::CycleRecord& r = ctl_.record();
  Snapshot s;
  s.cycle = ctl_.cycles();
  s.t = now_s_;
  s.state = state_;
  s.jogging = target_.jogging();
  s.override_now = target_.override_now();
  s.job = target_.job();
  s.job_kind = target_.current().kind;
  s.job_target = target_.current().target;
  s.job_progress = target_.progress();
  s.job_first_part = target_.current().first;
  bool ok = false;
  s.platform = measured_pose(ok);
  s.platform_ok = ok;
  s.ref = r.ref;
  s.rest = target_.rest();
  s.rest_seq = target_.rest_seq();
  s.payload = ctl_.payload();
  s.latency_ns = latency_ns;
  for (std::size_t i = 0; i < 3; ++i) {
    const canopen::DriveProxy& d = ctl_.master().drive(i);
    DriveSnapshot& o = s.drives[i];
    const auto k = static_cast<Eigen::Index>(i);
    o.node = d.node();
    o.statusword = d.feedback().statusword;
    o.cia402 = static_cast<std::uint8_t>(d.state());
    o.position = d.feedback().position;
    o.velocity = ctl_.velocity_estimate()[k];
    o.torque = d.feedback().torque;
    o.torque_model = r.tau_model[k];
    o.position_ref = r.d_ref[k];
    o.fault = (o.statusword & 0x0008) != 0;
    o.incremental = d.encoder() == canopen::EncoderKind::Incremental;
    o.homed = o.incremental && d.referenced();
    o.reference_lost = o.incremental && !o.homed && d.reference_note()[0] == 'l';  // "lost: ..."
  }
  static_cast<void>(snapshots_.try_push(s));
  const LifecycleState lc = ctl_.state();
  // What moved: from enabling to power off, not the standby's holding.
  if (lc >= LifecycleState::Enabling && lc <= LifecycleState::Disabling && state_ != GroupState::Standby) {
    controller::CycleRecord row = r;
    row.latency_ns = latency_ns;
    rows_pushed_ += rows_.try_push(row) ? 1 : 0;
  }
}

}  // namespace lindelta::cell
