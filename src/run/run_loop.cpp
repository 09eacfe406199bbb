#include "run_loop.hpp"

#include <chrono>
#include <cstdio>
#include <thread>

namespace lindelta::run::detail {

Loop::Loop(const RunOptions& opt, CycleController& ctl, can::Bus& bus, SimRig* rig, double period,
           const BusLogFile* bus_log)
    : opt_(opt), ctl_(ctl), bus_(bus), rig_(rig), bus_log_(bus_log), period_(period),
      clock_(static_cast<std::int64_t>(period * 1e9 + 0.5)) {
  clock_.start(rt::monotonic_ns() + clock_.period());
}

const CycleState& Loop::cycle(double t, bool motion_done) {
  CycleInput in;
  in.latency_ns = opt_.pace ? clock_.wait() : 0;
  in.now = rig_ ? rig_->hub().now() : bus_.now();
  in.t = t;
  in.motion_done = motion_done;
  if (opt_.stop) {
    in.signal = opt_.stop->signal.load(std::memory_order_relaxed);
    in.signals = opt_.stop->count.load(std::memory_order_relaxed);
  }
  in.fault = plant_fault_;
  const CycleState& st = ctl_.step(in);
  if (opt_.pace) latency.add(in.latency_ns);
  if (rig_) {
    const Status ps = rig_->advance(period_);
    if (ps != Status::Ok && plant_fault_.cause == Cause::None) {
      std::snprintf(plant_text_, sizeof plant_text_, "simulated robot: %s", to_string(ps).data());
      plant_fault_ = Event{Cause::Plant, 0, plant_text_};
    }
  }
  if (opt_.on_cycle) opt_.on_cycle(CycleView{ctl_.cycles(), t, rig_, st.lifecycle, ctl_.part()});
  // Virtual time, cycles back to back: faster than any writer, so wait for it
  // (a paced cycle never does: there a full ring drops and counts).
  if (bus_log_ && !opt_.pace)
    while (bus_log_->backlog() > bus_log_->capacity() / 2) std::this_thread::sleep_for(std::chrono::microseconds(200));
  return st;
}

}  // namespace lindelta::run::detail
