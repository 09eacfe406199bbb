#include "lindelta/controller/controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace lindelta::controller {

using canopen::Cia402State;

namespace {

std::array<int, kAxes> nodes_of(const canopen::MasterConfig& m) {
  if (m.axes.size() != kAxes)
    throw std::invalid_argument("controller: the master must have " + std::to_string(kAxes) + " axes, not " +
                                std::to_string(m.axes.size()));
  std::array<int, kAxes> n{};
  for (std::size_t i = 0; i < kAxes; ++i) n[i] = m.axes[i].node_id;
  return n;
}


}  // namespace

std::unique_ptr<ControlLaw> make_law(DriveMode mode, const ControlGains& gains) {
  if (mode == DriveMode::Csp) return std::make_unique<CspFeedforward>();
  return std::make_unique<CstComputedTorque>(gains);
}

void validate(const CycleConfig& c) {
  if (!(c.cycle_rate > 0) || !std::isfinite(c.cycle_rate)) throw std::invalid_argument("cycle_rate must be finite and > 0");
  if (!(c.torque_limit.array() > 0).all()) throw std::invalid_argument("torque_limit must be > 0 for every motor");
  if (!(c.overspeed > 0)) throw std::invalid_argument("overspeed must be > 0");
  if (!(c.following_error.window > 0) || !(c.following_error.time >= 0))
    throw std::invalid_argument("following_error: window must be > 0 and time >= 0");
}

Controller::Controller(const Robot& robot, can::Bus& bus, const canopen::MasterConfig& master, const CycleConfig& cycle,
                       std::unique_ptr<ControlLaw> law)
    : robot_(robot),
      cfg_(cycle),
      law_(std::move(law)),
      bus_(bus),
      master_(bus, master),
      lc_(cycle.lifecycle, 1.0 / cycle.cycle_rate, nodes_of(master)),
      period_(1.0 / cycle.cycle_rate),
      estimator_(VelocityEstimator::for_cycle_rate(cycle.cycle_rate)),
      following_(cycle.following_error, 1.0 / cycle.cycle_rate) {
  validate(cfg_);
  if (!law_) throw std::invalid_argument("controller: no control law");
  if (law_->mode() != master.mode)
    throw std::invalid_argument(std::string("controller: the control law commands ") + to_string(law_->mode()) +
                                " but the drives are configured for " + to_string(master.mode));
  if (std::abs(master.cycle_rate - cycle.cycle_rate) > 1e-9 * cycle.cycle_rate)
    throw std::invalid_argument("controller: the master's cycle rate differs from the cycle's");
}

void Controller::configure() {
  master_.configure();
  master_.start();
  lc_.configured(bus_.now());
}

Vec3 Controller::measured_position() const noexcept {
  Vec3 d;
  for (int i = 0; i < kAxes; ++i) d[i] = master_.drive(static_cast<std::size_t>(i)).feedback().position;
  return d;
}

// --- requests ---

bool Controller::enable() noexcept {
  refusal_[0] = '\0';
  if (lc_.state() == LifecycleState::Configured) {
    // Nothing moves on a position that means nothing, nor in a mode that is not the run's.
    for (std::size_t i = 0; i < kAxes; ++i) {
      const canopen::DriveProxy& d = master_.drive(i);
      if (d.encoder() == canopen::EncoderKind::Incremental && !d.referenced()) {
        const char* note = d.reference_note();
        const bool lost = note[0] == 'l';  // "lost: ..."
        std::snprintf(refusal_, sizeof refusal_, "node %d not homed (incremental encoder)%s%s", d.node(),
                      lost ? ": its reference was " : "", lost ? note : "");
        return false;
      }
      if (d.mode_shown() != canopen::mode_value(law_->mode()) || master_.homing_active()) {
        std::snprintf(refusal_, sizeof refusal_, "node %d: the run's mode is not back after homing (%s)", d.node(),
                      d.homing().reason[0] ? d.homing().reason : "still restoring it");
        return false;
      }
    }
    if (just_homed_ && !check_logged_) {
      std::snprintf(refusal_, sizeof refusal_, "%s", "the positions after homing are not checked yet");
      return false;
    }
    if (!lc_.ready(bus_.now())) return false;
  }
  return lc_.enable(bus_.now());
}

bool Controller::disable() noexcept {
  if (lc_.state() != LifecycleState::Moving && lc_.state() != LifecycleState::Enabling) return false;
  disable_req_ = true;
  return true;
}

void Controller::stop(int signal) noexcept {
  if (stop_signal_ == 0) stop_signal_ = signal == 0 ? -1 : signal;
  ++stops_;
}

void Controller::fault(const Event& why) noexcept {
  if (external_.cause != Cause::None || why.cause == Cause::None) return;
  std::snprintf(external_text_, sizeof external_text_, "%s", why.text ? why.text : "");
  external_ = Event{why.cause, why.node, external_text_};
}

bool Controller::reset() noexcept {
  if (!lc_.finished()) return false;
  reset_req_ = true;
  return true;
}

void Controller::follow(const Trajectory* target, PathSpan span) noexcept {
  target_ = target;
  live_ = nullptr;
  k_ = -std::lround(cfg_.lifecycle.start_hold / period_);
  if (!target) return;
  t_end_ = target->duration();
  path_begin_ = span.begin;
  path_end_ = std::min(span.end, t_end_);
}

void Controller::follow(const Motion* motion) noexcept {
  if (motion) follow(static_cast<const Trajectory*>(motion), PathSpan{motion->t_path(), motion->t_stop()});
  else follow(static_cast<const Trajectory*>(nullptr));
}

void Controller::follow(Target* live, PathSpan span) noexcept {
  follow(static_cast<const Trajectory*>(live), span);
  live_ = live;
}

bool Controller::set_payload(double kg) noexcept {
  if (!std::isfinite(kg) || kg < 0) return false;
  robot_.m_load = kg;
  return true;
}

// --- the cycle ---

void Controller::read(can::Nanos now) noexcept {
  ++cycle_;
  master_.read(now);
  rec_ = CycleRecord{};
  rec_.cycle = cycle_;
  obs_ = Observation{};
  obs_.cycle = cycle_;
  obs_.now = now;
  all_fresh_ = true;  // every drive has sent a TPDO since start
  for (std::size_t i = 0; i < kAxes; ++i) {
    const canopen::Feedback& fb = master_.drive(i).feedback();
    const auto k = static_cast<Eigen::Index>(i);
    rec_.d[k] = fb.position;
    rec_.tau_meas[k] = fb.torque;
    rec_.statusword[i] = fb.statusword;
    all_fresh_ = all_fresh_ && fb.tpdos > 0;
    obs_.drive[i].state = fb.state;
    obs_.drive[i].fresh = fb.fresh;
    obs_.drive[i].homing = master_.drive(i).homing().phase;
    obs_.drive[i].homing_restored = master_.drive(i).homing().restored;
  }
  st_.feedback = obs_.feedback = all_fresh_;
  if (all_fresh_) {
    if (!estimator_ready_) estimator_.reset(rec_.d);
    else estimator_.update(rec_.d);
    estimator_ready_ = true;
  }
  for (std::size_t i = 0; i < kAxes; ++i)
    obs_.drive[i].speed = estimator_ready_ ? std::abs(estimator_.velocity()[static_cast<Eigen::Index>(i)])
                                           : std::abs(master_.drive(i).feedback().velocity);
}

void Controller::update(can::Nanos now) noexcept {
  obs_.now = now;
  rec_.t = motion_time() - period_;  // the instant the TPDO describes
  Event ev;
  observe(ev);
  const bool following = this->following();
  if (following) {
    // A live target moves on before anything samples it this cycle.
    if (live_) live_->advance(motion_time() + law_->lead() * period_);
    supervise(ev);
    command(ev);
  } else {
    following_.reset();
  }
  if (ev.cause == Cause::None) ev = external_;
  obs_.fault = ev;
  obs_.signal = stop_signal_;
  obs_.signals = stops_;
  obs_.motion_done = disable_req_;
  obs_.segment = rec_.segment;
  const LifecycleState before = lc_.state();
  const Decision& dec = lc_.update(obs_);
  if (lc_.state() != LifecycleState::Moving && lc_.state() != LifecycleState::Enabling) disable_req_ = false;
  apply(dec);
  after_homing_decision(dec, before);
  observe_homing();
  if (!dec.follow) {
    rec_.segment = lc_.state() == LifecycleState::Homing ? Segment::Homing
                   : lc_.quick_stop()                    ? Segment::Fault
                   : lc_.stop_cycle()                    ? Segment::Halt
                                                         : Segment::Hold;
    rec_.tau_cmd = Vec3::Constant(none);  // nothing was commanded
  }
  if (just_homed_ && !check_logged_ && lc_.state() == LifecycleState::Configured && lc_.settled() &&
      obs_.fault.cause == Cause::None) {
    homing_.platform = meas_data_.P;  // FK of the positions after homing, checked this cycle
    homing_.completed = true;
    check_logged_ = true;
    log_homing(HomingEventKind::Checked);
  }
  if (following && lc_.following()) ++k_;
  if (reset_req_) step_reset();
  summarize();
}

void Controller::write(can::Nanos now) noexcept { master_.write(now); }

// Setpoints only while the lifecycle follows; goals from it always.
void Controller::apply(const Decision& dec) noexcept {
  if (dec.follow && following() && out_ok_) {
    for (std::size_t i = 0; i < kAxes; ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      if (law_->mode() == DriveMode::Csp) master_.drive(i).set_position(out_.position[k], out_.torque[k]);
      else master_.drive(i).set_torque(out_.torque[k]);
    }
  }
  for (std::size_t i = 0; i < kAxes; ++i) master_.drive(i).set_goal(dec.goal[i]);
}

// A reset in a final state: a fault reset to every drive in fault, latched
// events cleared, and once no drive is in fault the lifecycle starts again.
void Controller::step_reset() noexcept {
  bool clear = true;
  for (std::size_t i = 0; i < kAxes; ++i) {
    canopen::DriveProxy& d = master_.drive(i);
    if (d.health().reset_failed) {  // the drive keeps its fault: give up, stay where we are
      reset_req_ = false;
      return;
    }
    if (in_fault(d.state()) && !d.fault_reset_pending()) d.request_fault_reset();
    if (!d.fault_reset_pending() && !in_fault(d.state())) d.clear_events();
    clear = clear && d.feedback().fresh && !in_fault(d.state()) && !d.fault_reset_pending();
  }
  if (!clear) return;
  reset_req_ = false;
  stop_signal_ = stops_ = 0;
  external_ = Event{};
  disable_req_ = false;
  st_.fault = false;
  st_.reason = "";
  following_.reset();
  lc_.rearm(bus_.now());
}

void Controller::summarize() noexcept {
  bool enabled = true, disabled = true;
  for (std::size_t i = 0; i < kAxes; ++i) {
    const Cia402State s = master_.drive(i).state();
    enabled = enabled && s == Cia402State::OperationEnabled;
    disabled = disabled && (s == Cia402State::SwitchOnDisabled || s == Cia402State::ReadyToSwitchOn ||
                            s == Cia402State::SwitchedOn);
  }
  st_.all_enabled = all_fresh_ && enabled;
  st_.all_disabled = all_fresh_ && disabled;
  st_.lifecycle = lc_.state();
  const Outcome& out = lc_.outcome();
  if (is_fault(out.cause) && !st_.fault) {
    st_.fault = true;
    std::snprintf(reason_, sizeof reason_, "%s", out.text);
    st_.reason = reason_;
  }
}

}  // namespace lindelta::controller
