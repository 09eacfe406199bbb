#include "lindelta/run/cycle.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"

namespace lindelta::run {

using canopen::Cia402State;

namespace {

bool is_fault_cause(Cause c) noexcept { return c != Cause::None && c != Cause::Completed && c != Cause::Operator; }

}  // namespace

Event health_event(const canopen::Master& m) noexcept {
  if (m.stats().bus_off) return Event{Cause::BusOff, 0, "CAN bus-off"};
  for (std::size_t i = 0; i < m.size(); ++i) {
    const canopen::DriveProxy& d = m.drive(i);
    if (d.healthy()) continue;
    const canopen::Health& h = d.health();
    // The most specific condition names the class; the text is the drive's first cause.
    const Cause c = h.following_error ? Cause::FollowingError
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

CycleController::CycleController(const Robot& model, const ControllerConfig& cfg, canopen::Master& master,
                                 RecordLogger* logger, Lifecycle& lifecycle)
    : robot_(model),
      cfg_(cfg),
      master_(master),
      logger_(logger),
      lc_(lifecycle),
      period_(1.0 / cfg.cycle_rate),
      estimator_(VelocityEstimator::for_cycle_rate(cfg.cycle_rate)),
      following_(cfg.following_error, 1.0 / cfg.cycle_rate) {
  for (int i = 0; i < 3; ++i) tau_max_[i] = std::min(cfg.axis[i].max_torque, cfg.limits.max_torque[i]);
}

Vec3 CycleController::measured_position() const noexcept {
  Vec3 d;
  for (int i = 0; i < 3; ++i) d[i] = master_.drive(i).feedback().position;
  return d;
}

void CycleController::set_motion(const Trajectory* motion, PathSpan span) noexcept {
  motion_ = motion;
  if (!motion) return;
  t_end_ = motion->duration();
  path_begin_ = span.begin;
  path_end_ = std::min(span.end, t_end_);
}

void CycleController::set_motion(const Motion* motion) noexcept {
  if (motion)
    set_motion(static_cast<const Trajectory*>(motion), PathSpan{motion->t_path(), motion->t_stop()});
  else
    set_motion(static_cast<const Trajectory*>(nullptr));
}

bool CycleController::evaluate_at(double t, TorqueSample& out) noexcept {
  if (!motion_) return false;
  return evaluate(robot_, ref_data_, motion_->sample(std::clamp(t, 0.0, t_end_)), out) == Status::Ok;
}

void CycleController::seen(Event& ev, Cause cause, int node, const char* text) noexcept {
  if (ev.cause != Cause::None) return;
  std::snprintf(text_, sizeof text_, "%s", text);
  ev = Event{cause, node, text_};
}

// The measured state leaving the workspace is a fault even if the drives are fine.
void CycleController::check_workspace(const CycleRecord& rec, Event& ev) noexcept {
  const Status ms = joint_state(robot_, meas_data_, rec.d, estimator_.velocity());
  if (ms == Status::Ok) return;
  char text[160];
  const int chain = meas_data_.chain;
  char where[24] = "";
  if (chain >= 0) std::snprintf(where, sizeof where, " (chain %d)", chain + 1);
  if (lc_.state() == LifecycleState::Configured)  // before anything moved: where the robot stands
    std::snprintf(text, sizeof text, "actual slider positions (%.4f, %.4f, %.4f) m: %s%s", rec.d[0], rec.d[1], rec.d[2],
                  to_string(ms).data(), where);
  else
    std::snprintf(text, sizeof text, "measured state: %s%s", to_string(ms).data(), where);
  seen(ev, Cause::Workspace, chain >= 0 ? master_.drive(static_cast<std::size_t>(chain)).node() : 0, text);
}

// The reference for the record, and the following error (CST).
void CycleController::supervise(CycleRecord& rec, bool all_fresh, Event& ev) noexcept {
  TorqueSample at_meas;
  // The reference at the sampling instant, and the model torque at the middle
  // of the period the drive averaged its torque over.
  if (!evaluate_at(rec.t, at_meas)) seen(ev, Cause::ControlLaw, 0, "reference evaluation failed (model status not ok)");
  rec.ref = at_meas.ref.p;
  rec.d_ref = at_meas.d;
  if (!evaluate_at(rec.t - 0.5 * period_, at_meas))
    seen(ev, Cause::ControlLaw, 0, "reference evaluation failed (model status not ok)");
  rec.tau_model = at_meas.tau;
  if (!all_fresh) return;

  // In CST nobody else watches the following error: the drive only applies torque.
  if (cfg_.mode == DriveMode::Cst) {
    const int axis = following_.update(rec.d_ref, rec.d);
    if (axis >= 0) {
      char text[160];
      const int node = master_.drive(static_cast<std::size_t>(axis)).node();
      std::snprintf(text, sizeof text, "node %d: following error %.2f mm > window %.2f mm for more than %.0f ms (CST)",
                    node, following_.error(axis) * 1e3, following_.limit().window * 1e3, following_.limit().time * 1e3);
      seen(ev, Cause::FollowingError, node, text);
    }
  }
}

// This cycle's setpoints (sent only if the lifecycle still follows).
void CycleController::command(CycleRecord& rec, double t, Event& ev) noexcept {
  TorqueSample& target = target_;
  bool clamped = false;
  target_ok_ = false;
  if (cfg_.mode == DriveMode::Csp) {
    // The drive interpolates to its target over the coming period.
    if (!evaluate_at(t + period_, target)) return seen(ev, Cause::ControlLaw, 0, "reference evaluation failed (model status not ok)");
    rec.tau_cmd = csp_feedforward(target, tau_max_, &clamped);
  } else {
    // Computed torque on the state predicted to now (the TPDO is one period old).
    if (!evaluate_at(t, target)) return seen(ev, Cause::ControlLaw, 0, "reference evaluation failed (model status not ok)");
    const Vec3 dd = estimator_.velocity();
    const Vec3 d_now = rec.d + period_ * dd;
    const Status cs =
        computed_torque(robot_, meas_data_, target, d_now, dd, cfg_.gains, tau_max_, rec.tau_cmd, &clamped);
    if (cs == Status::NonFinite || cs == Status::Inconsistent) {
      rec.tau_cmd.setZero();
      return seen(ev, Cause::ControlLaw, 0, "computed-torque law: measured state unusable");
    }
  }
  clamped_ += clamped;
  target_ok_ = true;
}

const CycleState& CycleController::step(const CycleInput& in) noexcept {
  ++cycle_;
  master_.read(in.now);

  CycleRecord rec;
  rec.cycle = cycle_;
  rec.latency_ns = in.latency_ns;
  Observation o;
  o.cycle = cycle_;
  o.now = in.now;
  bool all_fresh = true;
  for (int i = 0; i < 3; ++i) {
    const canopen::Feedback& fb = master_.drive(i).feedback();
    rec.d[i] = fb.position;
    rec.tau_meas[i] = fb.torque;
    rec.statusword[i] = fb.statusword;
    all_fresh = all_fresh && fb.tpdos > 0;
    o.drive[static_cast<std::size_t>(i)].state = fb.state;
    o.drive[static_cast<std::size_t>(i)].fresh = fb.fresh;
  }
  st_.feedback = all_fresh;
  o.feedback = all_fresh;
  if (all_fresh) {
    if (!estimator_ready_) {
      estimator_.reset(rec.d);
      estimator_ready_ = true;
    } else {
      estimator_.update(rec.d);
    }
  }
  for (int i = 0; i < 3; ++i)
    o.drive[static_cast<std::size_t>(i)].speed = estimator_ready_ ? std::abs(estimator_.velocity()[i])
                                                                  : std::abs(master_.drive(i).feedback().velocity);

  // What the drives and the bus report (drive fault, EMCY, heartbeat, ...).
  Event ev;
  if (all_fresh) ev = health_event(master_);

  const bool following = lc_.following() && motion_ != nullptr;
  const double tm = in.t - period_;  // the instant the TPDO describes
  rec.t = tm;
  // The measured state leaving the workspace (while enabling or moving) names
  // the cause even when a drive reports its consequence (a following error) in
  // the same TPDO.
  if (all_fresh && (following || lc_.state() == LifecycleState::Enabling || lc_.state() == LifecycleState::Configured)) {
    Event ws;
    check_workspace(rec, ws);
    if (ws.cause != Cause::None) ev = ws;
  }
  if (following) {
    supervise(rec, all_fresh, ev);
    command(rec, in.t, ev);
    rec.phase = tm < 0 ? Phase::Hold : tm < path_begin_ ? Phase::Approach : tm < path_end_ ? Phase::Path
              : tm <= t_end_ ? Phase::Stop : Phase::Halt;
    rec.part = motion_->part_at(tm);
  } else {
    following_.reset();
  }
  if (ev.cause == Cause::None) ev = in.fault;  // the simulated robot
  // A record that cannot be written stops the motion: nothing may go unlogged.
  if (ev.cause == Cause::None && logger_ && logger_->failed()) ev = Event{Cause::Logger, 0, "run.csv not written (the logger failed)"};
  o.fault = ev;
  o.signal = in.signal;
  o.signals = in.signals;
  o.motion_done = in.motion_done;
  o.part = rec.phase;

  const Decision& dec = lc_.update(o);
  if (dec.follow && following && target_ok_) {
    const TorqueSample& target = target_;
    for (int i = 0; i < 3; ++i) {
      if (cfg_.mode == DriveMode::Csp) master_.drive(i).set_position(target.d[i], rec.tau_cmd[i]);
      else master_.drive(i).set_torque(rec.tau_cmd[i]);
    }
  }
  for (std::size_t i = 0; i < 3; ++i) master_.drive(i).set_goal(dec.goal[i]);
  master_.write(in.now);  // RPDOs, then SYNC

  const LifecycleState ls = lc_.state();
  if (!dec.follow) rec.phase = lc_.quick_stop() ? Phase::Fault : lc_.stop_cycle() ? Phase::Halt : Phase::Hold;
  part_ = rec.phase;
  bool enabled = true, disabled = true;
  for (int i = 0; i < 3; ++i) {
    const Cia402State s = master_.drive(i).state();
    enabled = enabled && s == Cia402State::OperationEnabled;
    disabled = disabled && (s == Cia402State::SwitchOnDisabled || s == Cia402State::ReadyToSwitchOn ||
                            s == Cia402State::SwitchedOn);
  }
  st_.all_enabled = all_fresh && enabled;
  st_.all_disabled = all_fresh && disabled;
  st_.lifecycle = ls;
  const Outcome& out = lc_.outcome();
  if (is_fault_cause(out.cause) && !st_.fault) {
    st_.fault = true;
    std::snprintf(reason_, sizeof reason_, "%s", out.text);
    st_.reason = reason_;
  }

  // Rows from the moment anything may be enabled to the end of the stop.
  if (logger_ && ls >= LifecycleState::Enabling && ls != LifecycleState::Aborted) logger_->push(rec);
  return st_;
}

}  // namespace lindelta::run
