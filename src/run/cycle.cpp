#include "lindelta/run/cycle.hpp"

#include <algorithm>
#include <cstdio>

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"

namespace lindelta::run {

using canopen::Cia402State;

CycleController::CycleController(const Robot& model, const ControllerConfig& cfg, canopen::Master& master,
                                 RecordLogger* logger)
    : robot_(model),
      cfg_(cfg),
      master_(master),
      logger_(logger),
      period_(1.0 / cfg.cycle_rate),
      estimator_(VelocityEstimator::for_cycle_rate(cfg.cycle_rate)) {
  for (int i = 0; i < 3; ++i) tau_max_[i] = std::min(cfg.axis[i].max_torque, cfg.limits.max_torque);
}

Vec3 CycleController::measured_position() const noexcept {
  Vec3 d;
  for (int i = 0; i < 3; ++i) d[i] = master_.drive(i).feedback().position;
  return d;
}

void CycleController::fault(const char* reason) noexcept {
  if (!st_.fault) {
    st_.fault = true;
    std::snprintf(reason_, sizeof reason_, "%s", reason);
    st_.reason = reason_;
  }
  cmd_ = Command::QuickStop;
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

const CycleState& CycleController::step(can::Nanos now, double t, std::int64_t latency_ns) noexcept {
  ++cycle_;
  master_.read(now);

  CycleRecord rec;
  rec.cycle = cycle_;
  rec.latency_ns = latency_ns;
  bool all_fresh = true;
  for (int i = 0; i < 3; ++i) {
    const canopen::Feedback& fb = master_.drive(i).feedback();
    rec.d[i] = fb.position;
    rec.tau_meas[i] = fb.torque;
    rec.statusword[i] = fb.statusword;
    all_fresh = all_fresh && fb.tpdos > 0;
  }
  st_.feedback = all_fresh;

  // Health first: any drive fault, lost heartbeat, following error or bus-off
  // stops every axis in this same cycle's write.
  if (all_fresh && cmd_ != Command::Idle && !master_.healthy()) fault(master_.reason());

  if (all_fresh) {
    if (!estimator_ready_) {
      estimator_.reset(rec.d);
      estimator_ready_ = true;
    } else {
      estimator_.update(rec.d);
    }
  }

  const bool moving = cmd_ == Command::Move && motion_ != nullptr;
  TorqueSample at_meas, target;
  const double tm = t - period_;  // the instant the TPDO describes
  rec.t = tm;
  rec.phase = moving ? (tm < 0 ? Phase::Hold : tm < path_begin_ ? Phase::Approach
                        : tm < path_end_ ? Phase::Path : tm <= t_end_ ? Phase::Stop : Phase::Halt)
                     : (cmd_ == Command::QuickStop ? Phase::Fault : Phase::Hold);
  if (moving && !st_.fault) {
    // For the record: the reference at the sampling instant, and the model
    // torque at the middle of the period the drive averaged its torque over.
    if (!evaluate_at(tm, at_meas)) fault("reference evaluation failed (model status not ok)");
    rec.ref = at_meas.ref.p;
    rec.d_ref = at_meas.d;
    if (!evaluate_at(tm - 0.5 * period_, at_meas)) fault("reference evaluation failed (model status not ok)");
    rec.tau_model = at_meas.tau;
  }

  // Measured state leaving the workspace is a fault even if the drives are fine.
  if (moving && all_fresh && !st_.fault) {
    const Status ms = joint_state(robot_, meas_data_, rec.d, estimator_.velocity());
    if (ms != Status::Ok) {
      char text[96];
      if (meas_data_.chain >= 0)
        std::snprintf(text, sizeof text, "measured state: %s (chain %d)", to_string(ms).data(), meas_data_.chain + 1);
      else
        std::snprintf(text, sizeof text, "measured state: %s", to_string(ms).data());
      fault(text);
    }
  }

  if (moving && !st_.fault) {
    bool clamped = false;
    if (cfg_.mode == DriveMode::Csp) {
      // The drive interpolates to its target over the coming period.
      if (!evaluate_at(t + period_, target)) {
        fault("reference evaluation failed (model status not ok)");
      } else {
        rec.tau_cmd = csp_feedforward(target, tau_max_, &clamped);
        for (int i = 0; i < 3; ++i) master_.drive(i).set_position(target.d[i], rec.tau_cmd[i]);
      }
    } else {
      // Computed torque on the state predicted to now (the TPDO is one period old).
      if (!evaluate_at(t, target)) {
        fault("reference evaluation failed (model status not ok)");
      } else {
        const Vec3 dd = estimator_.velocity();
        const Vec3 d_now = rec.d + period_ * dd;
        const Status cs = computed_torque(robot_, meas_data_, target, d_now, dd, cfg_.gains, tau_max_, rec.tau_cmd,
                                          &clamped);
        if (cs == Status::NonFinite || cs == Status::Inconsistent) {
          fault("computed-torque law: measured state unusable");
          rec.tau_cmd.setZero();
        }
        for (int i = 0; i < 3; ++i) master_.drive(i).set_torque(rec.tau_cmd[i]);
      }
    }
    clamped_ += clamped;
  }
  // Goals last: a fault found above has turned the command into QuickStop.
  for (int i = 0; i < 3; ++i) {
    canopen::DriveProxy& dr = master_.drive(i);
    switch (cmd_) {
      case Command::Idle:
        break;
      case Command::Enable:
      case Command::Move:
        dr.request_enable();
        break;
      case Command::Disable:
        dr.request_disable();
        break;
      case Command::QuickStop:
        dr.request_quick_stop();
        break;
    }
  }

  master_.write(now);  // RPDOs, then SYNC

  bool enabled = true, disabled = true, stopped = true;
  for (int i = 0; i < 3; ++i) {
    const Cia402State s = master_.drive(i).state();
    enabled = enabled && s == Cia402State::OperationEnabled;
    disabled = disabled && (s == Cia402State::SwitchOnDisabled || s == Cia402State::ReadyToSwitchOn ||
                            s == Cia402State::SwitchedOn);
    stopped = stopped && (s != Cia402State::OperationEnabled && s != Cia402State::FaultReactionActive);
  }
  st_.all_enabled = all_fresh && enabled;
  st_.all_disabled = all_fresh && disabled;
  st_.all_stopped = all_fresh && stopped;

  if (logger_ && cmd_ != Command::Idle) logger_->push(rec);
  return st_;
}

}  // namespace lindelta::run
