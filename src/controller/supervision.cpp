// What update() checks before it commands: the drives' health, the measured
// state against the workspace and the speed limit, the reference for the
// record and the controller's own following-error supervision.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "lindelta/controller/controller.hpp"
#include "lindelta/model/kinematics.hpp"

namespace lindelta::controller {

Event health_event(const canopen::Master& m) noexcept {
  if (m.stats().bus_off) return Event{Cause::BusOff, 0, "CAN bus-off"};
  for (std::size_t i = 0; i < m.size(); ++i) {
    const canopen::DriveProxy& d = m.drive(i);
    if (d.healthy()) continue;
    const canopen::Health& h = d.health();
    // The most specific condition names the class; the text is the drive's first cause.
    const Cause c = h.reference_lost || h.position_jump ? Cause::ReferenceLost
                    : h.following_error ? Cause::FollowingError
                    : h.not_following ? Cause::NotFollowing
                    : h.malformed     ? Cause::Malformed
                    : h.pdo_timeout   ? Cause::PdoTimeout
                    : h.heartbeat_lost ? Cause::HeartbeatLost
                    : h.rebooted      ? Cause::Rebooted
                    : h.emcy          ? Cause::Emcy
                                      : Cause::DriveFault;
    return Event{c, d.node(), d.reason()};
  }
  return Event{};
}

void Controller::seen(Event& ev, Cause cause, int node, const char* text) noexcept {
  if (ev.cause != Cause::None) return;
  std::snprintf(text_, sizeof text_, "%s", text);
  ev = Event{cause, node, text_};
}

// A planned trajectory is held at its start before t = 0 and at its end
// after; a live target is sampled where the cycle is (it placed its moves on
// that clock itself).
bool Controller::evaluate_at(double t, TorqueSample& out) noexcept {
  if (!target_) return false;
  const double ts = live_ ? t : std::clamp(t, 0.0, t_end_);
  return evaluate(robot_, ref_data_, target_->sample(ts), out) == Status::Ok;
}

Segment Controller::segment_at(double tm) const noexcept {
  return tm < 0 ? Segment::Hold : tm < path_begin_ ? Segment::Approach : tm < path_end_ ? Segment::Path
         : tm <= t_end_ ? Segment::Stop : Segment::Halt;
}

// The drives' health, and the measured state: leaving the workspace names the
// cause even when a drive reports its consequence (a following error) in the
// same TPDO.
void Controller::observe(Event& ev) noexcept {
  if (!all_fresh_) return;
  ev = health_event(master_);
  const LifecycleState s = lc_.state();
  if (s == LifecycleState::Homing || master_.homing_active()) supervise_homing(ev);
  // Positions of an axis that is not referenced mean nothing: no workspace to check them against.
  const bool usable = references_usable() && s != LifecycleState::Homing;
  if (usable && (following() || s == LifecycleState::Enabling || s == LifecycleState::Configured)) {
    Event ws;
    check_workspace(ws);
    if (ws.cause != Cause::None) ev = ws;
  }
  if (ev.cause == Cause::None && (s == LifecycleState::Enabling || s == LifecycleState::Moving)) check_speed(ev);
}

void Controller::check_workspace(Event& ev) noexcept {
  const Status ms = joint_state(robot_, meas_data_, rec_.d, estimator_.velocity());
  if (ms == Status::Ok) return;
  char text[240];
  const int chain = meas_data_.chain;
  char where[24] = "";
  if (chain >= 0) std::snprintf(where, sizeof where, " (chain %d)", chain + 1);
  if (lc_.state() == LifecycleState::Configured && just_homed_ && !check_logged_) {  // the reference just found
    std::snprintf(text, sizeof text, "after homing the slider positions (%.4f, %.4f, %.4f) m are %s%s: the reference "
                  "is wrong (homing.offset against where the switches are?); nothing moves", rec_.d[0], rec_.d[1],
                  rec_.d[2], to_string(ms).data(), where);
    if (homing_.count == 0 || homing_.events[static_cast<std::size_t>(homing_.count - 1)].kind != HomingEventKind::Refused)
      log_homing(HomingEventKind::Refused);
  } else if (lc_.state() == LifecycleState::Configured)  // before anything moved: where the robot stands
    std::snprintf(text, sizeof text, "actual slider positions (%.4f, %.4f, %.4f) m: %s%s", rec_.d[0], rec_.d[1],
                  rec_.d[2], to_string(ms).data(), where);
  else
    std::snprintf(text, sizeof text, "measured state: %s%s", to_string(ms).data(), where);
  seen(ev, Cause::Workspace, chain >= 0 ? master_.drive(static_cast<std::size_t>(chain)).node() : 0, text);
}

// A slider faster than the supervision limit: the law, the plant or a drive
// has gone wrong, whatever the following error says.
void Controller::check_speed(Event& ev) noexcept {
  for (std::size_t i = 0; i < kAxes; ++i) {
    const double v = obs_.drive[i].speed;
    if (!(v > cfg_.overspeed)) continue;
    char text[160];
    const int node = master_.drive(i).node();
    std::snprintf(text, sizeof text, "node %d: slider speed %.3g m/s above the supervision limit %.3g m/s", node, v,
                  cfg_.overspeed);
    return seen(ev, Cause::Overspeed, node, text);
  }
}

// The reference for the record at the sampling instant, the model torque at
// the middle of the period the drive averaged its torque over, and (for a
// law whose drives do not watch it) the following error.
void Controller::supervise(Event& ev) noexcept {
  const double tm = rec_.t;
  rec_.segment = segment_at(tm);
  rec_.move = target_->part_at(tm);
  TorqueSample at_meas;
  if (!evaluate_at(tm, at_meas)) seen(ev, Cause::ControlLaw, 0, "reference evaluation failed (model status not ok)");
  rec_.ref = at_meas.ref.p;
  rec_.d_ref = at_meas.d;
  if (!evaluate_at(tm - 0.5 * period_, at_meas))
    seen(ev, Cause::ControlLaw, 0, "reference evaluation failed (model status not ok)");
  rec_.tau_model = at_meas.tau;
  if (!all_fresh_ || law_->mode() == DriveMode::Csp) return;
  const int axis = following_.update(rec_.d_ref, rec_.d);
  if (axis < 0) return;
  char text[160];
  const int node = master_.drive(static_cast<std::size_t>(axis)).node();
  std::snprintf(text, sizeof text, "node %d: following error %.2f mm > window %.2f mm for more than %.0f ms (%s)", node,
                following_.error(axis) * 1e3, following_.limit().window * 1e3, following_.limit().time * 1e3,
                law_->mode() == DriveMode::Cst ? "CST" : "controller");
  seen(ev, Cause::FollowingError, node, text);
}

// This cycle's command (sent only if the lifecycle still follows): the law on
// the reference at the instant the command is for and the measured state
// predicted to it (the TPDO is one period old).
void Controller::command(Event& ev) noexcept {
  out_ok_ = false;
  const double lead = law_->lead();
  const double t_cmd = motion_time() + lead * period_;
  TorqueSample target;
  if (!evaluate_at(t_cmd, target)) return seen(ev, Cause::ControlLaw, 0, "reference evaluation failed (model status not ok)");
  const Vec3 dd = estimator_.velocity();
  const Vec3 d_pred = rec_.d + (1.0 + lead) * period_ * dd;
  const LawInput in{target, d_pred, dd, cfg_.torque_limit, period_};
  out_ = LawOutput{};
  if (law_->compute(robot_, law_data_, in, out_) != Status::Ok || !out_.position.allFinite() || !out_.torque.allFinite()) {
    rec_.tau_cmd.setZero();
    return seen(ev, Cause::ControlLaw, 0, "control law: measured state unusable");
  }
  const Vec3 raw = out_.torque;
  out_.torque = raw.cwiseMax(-cfg_.torque_limit).cwiseMin(cfg_.torque_limit);
  clamped_ += out_.torque != raw;
  rec_.tau_cmd = out_.torque;
  out_ok_ = true;
}

}  // namespace lindelta::controller
