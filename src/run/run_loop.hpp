// The thin fixed-rate loop around CycleController::step: wait for the next
// absolute deadline (when paced), one cycle, then the simulated drives and
// robot move on (--bus sim), then the test hook. A failing simulated robot
// becomes the next cycle's fault; so does a logger that cannot write.
#pragma once
#include <cstdint>

#include "lindelta/rt/latency_histogram.hpp"
#include "lindelta/rt/periodic.hpp"
#include "lindelta/run/bus_log_file.hpp"
#include "lindelta/run/cycle.hpp"
#include "lindelta/run/run.hpp"

namespace lindelta::run::detail {

class Loop {
 public:
  // With `bus_log`, an unpaced run waits for its writer rather than lose frames.
  Loop(const RunOptions& opt, CycleController& ctl, can::Bus& bus, SimRig* rig, double period,
       const BusLogFile* bus_log = nullptr);
  // One cycle at motion time t.
  const CycleState& cycle(double t, bool motion_done);
  rt::LatencyHistogram latency;
  std::uint64_t overruns() const noexcept { return clock_.overruns(); }

 private:
  const RunOptions& opt_;
  CycleController& ctl_;
  can::Bus& bus_;
  SimRig* rig_;
  const BusLogFile* bus_log_;
  double period_;
  rt::PeriodicClock clock_;
  Event plant_fault_;
  char plant_text_[96] = {};
};

}  // namespace lindelta::run::detail
