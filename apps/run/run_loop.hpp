// The thin fixed-rate loop of a run around Controller's read / update /
// write: wait for the next absolute deadline (when paced), pass on what came
// from outside the cycle (a signal, a failing simulated robot or logger),
// one cycle, the record to the logger, then the simulated drives and robot
// move on (--bus sim), then the test hook.
#pragma once
#include <cstdint>

#include "lindelta/controller/controller.hpp"
#include "lindelta/rt/latency_histogram.hpp"
#include "lindelta/rt/periodic.hpp"
#include "lindelta/run/bus_log_file.hpp"
#include "lindelta/run/record.hpp"
#include "lindelta/run/run.hpp"

namespace lindelta::run::detail {

class Loop {
 public:
  // With `bus_log`, an unpaced run waits for its writer rather than lose frames.
  Loop(const RunOptions& opt, controller::Controller& ctl, can::Bus& bus, sim::Rig* rig, RecordLogger* logger,
       const BusLogFile* bus_log = nullptr);
  // One cycle; `done`: the motion and its dwell are over (hold to standstill, power off).
  void cycle(bool done);
  rt::LatencyHistogram latency;
  std::uint64_t overruns() const noexcept { return clock_.overruns(); }

 private:
  void pass_on_requests(bool done) noexcept;
  void record(std::int64_t latency_ns) noexcept;

  const RunOptions& opt_;
  controller::Controller& ctl_;
  can::Bus& bus_;
  sim::Rig* rig_;
  RecordLogger* logger_;
  const BusLogFile* bus_log_;
  double period_;
  rt::PeriodicClock clock_;
  int stops_seen_ = 0;
  bool plant_failed_ = false, logger_failed_ = false;
  char plant_text_[96] = {};
};

}  // namespace lindelta::run::detail
