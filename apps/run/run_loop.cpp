#include "run_loop.hpp"

#include <chrono>
#include <cstdio>
#include <thread>

namespace lindelta::run::detail {

using controller::Event;

Loop::Loop(const RunOptions& opt, controller::Controller& ctl, can::Bus& bus, sim::Rig* rig, RecordLogger* logger,
           const BusLogFile* bus_log)
    : opt_(opt), ctl_(ctl), bus_(bus), rig_(rig), logger_(logger), bus_log_(bus_log), period_(ctl.period()),
      clock_(static_cast<std::int64_t>(ctl.period() * 1e9 + 0.5)) {
  clock_.start(rt::monotonic_ns() + clock_.period());
}

// A signal is a stop request (each one counted, only the first obeyed); a
// record that cannot be written stops the motion: nothing may go unlogged.
void Loop::pass_on_requests(bool done) noexcept {
  if (opt_.stop) {
    const int n = opt_.stop->count.load(std::memory_order_relaxed);
    const int signal = opt_.stop->signal.load(std::memory_order_relaxed);
    for (; stops_seen_ < n; ++stops_seen_) ctl_.stop(signal);
  }
  if (logger_ && logger_->failed() && !logger_failed_) {
    logger_failed_ = true;
    ctl_.fault(Event{Cause::Logger, 0, "run.csv not written (the logger failed)"});
  }
  if (done) ctl_.disable();
}

// Rows from the moment anything may be enabled to the end of the stop.
void Loop::record(std::int64_t latency_ns) noexcept {
  const LifecycleState s = ctl_.state();
  // Not while homing: the positions change their reference on the way (the report lists the homing).
  if (!logger_ || s < LifecycleState::Enabling || s == LifecycleState::Aborted || s == LifecycleState::Homing) return;
  CycleRecord r = ctl_.record();
  r.latency_ns = latency_ns;
  if (rig_) r.true_d = rig_->sampled_d();  // where the sliders were when the drives sampled this row's d
  logger_->push(r);
}

void Loop::cycle(bool done) {
  const std::int64_t latency_ns = opt_.pace ? clock_.wait() : 0;
  const can::Nanos now = rig_ ? rig_->now() : bus_.now();
  pass_on_requests(done);
  const double t = ctl_.motion_time();
  ctl_.read(now);
  ctl_.update(now);
  ctl_.write(now);
  if (opt_.pace) latency.add(latency_ns);
  record(latency_ns);
  if (rig_) {
    const Status ps = rig_->advance(period_);
    if (ps != Status::Ok && !plant_failed_) {
      plant_failed_ = true;
      std::snprintf(plant_text_, sizeof plant_text_, "simulated robot: %s", to_string(ps).data());
      ctl_.fault(Event{Cause::Plant, 0, plant_text_});
    }
  }
  if (opt_.hooks.on_cycle)
    opt_.hooks.on_cycle(CycleView{ctl_.cycles(), t, rig_, ctl_.state(), ctl_.record().segment});
  // Virtual time, cycles back to back: faster than any writer, so wait for it
  // (a paced cycle never does: there a full ring drops and counts).
  if (bus_log_ && !opt_.pace)
    while (bus_log_->backlog() > bus_log_->capacity() / 2) std::this_thread::sleep_for(std::chrono::microseconds(200));
}

}  // namespace lindelta::run::detail
