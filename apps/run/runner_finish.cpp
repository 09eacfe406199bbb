// The end of a run: why it ended, the report's figures, the files, leaving
// the bus; the exit status decided once, at the end, from all of it.
#include <fmt/format.h>

#include "lindelta/io/write_error.hpp"
#include "lindelta/run/torque_stats.hpp"
#include "runner.hpp"

namespace lindelta::run::detail {

using controller::Outcome;

// Completed or not, and why not, in words.
void Runner::outcome() {
  const controller::Lifecycle& lc = ctl_->lifecycle();
  const Outcome& o = lc.outcome();
  RunReport& rep = res_.report;
  res_.final_state = lc.state();
  for (const controller::DriveStop& d : lc.drives()) res_.moved = res_.moved || d.ever_enabled;
  res_.cause = o.cause;
  res_.signal = o.signal;
  const std::string where = seen_while();
  rep.lifecycle = make_lifecycle_report(lc, where, t0_);
  rep.lifecycle.homing = make_homing_report(ctl_->homing_record(), t0_);
  const bool before_motion = lc.state() == LifecycleState::Aborted;
  const std::string text = !detail_.empty() ? detail_ : std::string(o.text);
  if (opt_.home_only && o.cause == Cause::None && ctl_->homing_record().completed) {
    res_.completed = true;  // lindelta_ctrl home: referenced, powered off, nothing else to do
  } else if (o.cause == Cause::Logger) {
    res_.error = fmt::format("run.csv not written, motion stopped: {}", logger_ ? logger_->error() : "");
  } else if (o.cause == Cause::Completed && lc.state() == LifecycleState::Released) {
    res_.completed = true;
  } else if (o.cause == Cause::Completed) {
    res_.error = fmt::format("motion completed, but the stop did not end cleanly: {}",
                             rep.lifecycle.notes.empty() ? "see the report" : rep.lifecycle.notes.front());
  } else if (o.cause == Cause::Operator) {
    res_.error = fmt::format("stopped by the operator ({}) {}{}", signal_name(o.signal),
                             before_motion ? "before motion, during " : "while ", where);
  } else if (before_motion && controller::is_fault(o.cause) && o.cause != Cause::BringUp) {
    res_.error = fmt::format("refusing to move: {}", text);
  } else {
    res_.error = before_motion ? text : fmt::format("{}; seen while {}", text, where);
  }
  if (logger_ && logger_->failed() && res_.completed)  // the motion ended before the write error was seen
    write_failure_ = std::string("run.csv not written: ") + logger_->error();
}

void Runner::statistics() {
  RunReport& rep = res_.report;
  if (logger_) {
    rep.path = logger_->path_stats().result();
    rep.motion = logger_->motion_stats().result();
    rep.moves.clear();
    for (const TorqueStats& ps : logger_->move_stats()) rep.moves.push_back(ps.result());
    rep.rows_written = logger_->rows_written();
    rep.rows_seen = logger_->rows_seen();
    rep.cycles.ring_drops = logger_->dropped();
  }
  if (rig_) {  // sim.engine and its loop-closure drift
    const sim::ClosureDrift drift = rig_->plant().drift();
    rep.sim_engine = rig_->plant().engine();
    rep.closure_max_m = drift.max_position, rep.closure_rms_m = drift.rms_position, rep.closure_velocity_max = drift.max_velocity;
  }
  CycleStats& cs = rep.cycles;
  cs.cycles = ctl_->cycles();
  cs.torque_clamped = ctl_->clamped_cycles();
  if (loop_) {
    cs.latency_p50_us = loop_->latency.quantile_ns(0.5) * 1e-3;
    cs.latency_p99_us = loop_->latency.quantile_ns(0.99) * 1e-3;
    cs.latency_p999_us = loop_->latency.quantile_ns(0.999) * 1e-3;
    cs.latency_max_us = loop_->latency.max_ns() * 1e-3;
    cs.latency_mean_us = loop_->latency.mean_ns() * 1e-3;
    cs.overruns = loop_->overruns();
  }
  const canopen::MasterStats& ms = ctl_->master().stats();
  cs.bus_tx_full = ms.tx_full;
  cs.bus_tx_errors = ms.tx_errors;
  cs.bus_rx_errors = ms.rx_errors;
  cs.bus_error_frames = ms.error_frames;
  cs.unexpected_frames = ms.unexpected;
  cs.malformed_frames = ms.malformed;
}

// 0x1016 put back, NMT pre-operational: on every exit path; then the bus log
// (after the release: its frames are on record too).
void Runner::leave_bus() {
  const canopen::ReleaseResult rel = ctl_->release();
  for (const auto& e : rel.restore_failed) say(fmt::format("warning: leaving the bus: {}", e.what()));
  for (int node : rel.nmt_failed) say(fmt::format("warning: leaving the bus: node {}: NMT not sent", node));
  if (!bus_log_) return;
  bus_log_->finish();
  say(fmt::format("bus log: {}: {} frames", bus_log_->path(), bus_log_->frames_written()));
  if (bus_log_->dropped()) say(fmt::format("warning: bus log: {} frames not logged (its ring was full)", bus_log_->dropped()));
  if (bus_log_->failed()) {
    say("error: bus log not written: " + bus_log_->error());
    if (write_failure_.empty()) write_failure_ = "bus log not written: " + bus_log_->error();
  }
}

RunResult Runner::finish() {
  if (logger_) {
    logger_->finish();
    res_.rows = logger_->rows();
  }
  outcome();
  statistics();
  res_.report.completed = res_.completed && write_failure_.empty();
  res_.report.outcome = res_.report.completed ? "completed" : !res_.error.empty() ? res_.error : write_failure_;
  try {
    write_report_files(res_.report, opt_.out_dir);
  } catch (const io::WriteError& e) {  // the drives are already stopped: say so, exit 8
    say(fmt::format("error: report not written: {}", e.what()));
    if (write_failure_.empty()) write_failure_ = fmt::format("report not written: {}", e.what());
  }
  leave_bus();
  // The one place the status is decided: a file not written wins over a completed motion.
  const bool write_failed = !write_failure_.empty() || (logger_ && logger_->failed());
  if (write_failed && res_.completed) res_.error = write_failure_;
  if (write_failed) res_.completed = false;
  res_.status = write_failed ? ExitStatus::WriteError : exit_status(res_);
  say(fmt::format("lifecycle: {} ({})", controller::to_string(ctl_->state()), res_.completed ? "completed" : res_.error));
  return std::move(res_);
}

}  // namespace lindelta::run::detail
