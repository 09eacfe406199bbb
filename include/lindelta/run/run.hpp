// `lindelta_ctrl run`: bring up the bus and the drives, check the whole
// commanded motion before anything moves, run it in a fixed-rate loop, stop,
// and write DIR/run.csv, DIR/report.txt and DIR/report.json.
#pragma once
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lindelta/config/load.hpp"
#include "lindelta/run/exit_status.hpp"
#include "lindelta/run/record.hpp"
#include "lindelta/run/report.hpp"
#include "lindelta/run/sim_rig.hpp"
#include "lindelta/trajectory/trajectory.hpp"

namespace lindelta::run {

struct RunOptions {
  std::string trajectory = "load-x";
  // If set, the path to run (e.g. a designed excitation) instead of the named one.
  std::shared_ptr<const Trajectory> path;
  std::optional<DriveMode> mode;    // default: the config's
  std::string bus = "sim";          // "sim" or a SocketCAN interface (vcan0, can0)
  std::string out_dir = "out";
  double duration = -1;             // path duration [s]; < 0: the trajectory's own
  double dwell = 0.1;               // hold the final pose this long before disabling [s]
  std::optional<double> payload;    // [kg]; default: the trajectory's, else robot.payload
  RecordChoice record;              // which rows go to run.csv (the report sees every row)
  bool keep_rows = false;           // tests: RunResult::rows holds every row (memory grows)
  bool pace = true;                 // absolute-time sleeps at the cycle rate (sim may run unpaced)
  bool realtime = true;             // mlockall + SCHED_FIFO when permitted
  Vec3 sim_start{0.0, 0.0, -0.85};  // where the simulated robot stands at power-on
  const std::atomic<bool>* stop = nullptr;  // set (e.g. by SIGINT) to quick-stop and end the run
  // Called after every cycle with the cycle count and motion time; the rig is
  // null unless the bus is "sim". For tests (fault injection).
  std::function<void(std::uint64_t, double, SimRig*)> on_cycle;
  std::function<void(const std::string&)> info;  // progress lines (default: none)
};

struct RunResult {
  bool completed = false;  // the motion ran to its end and the drives were disabled
  bool moved = false;      // drives were enabled and a motion commanded
  std::string error;       // why not completed ("" if it did)
  RunReport report;
  run::ExitStatus status = run::ExitStatus::Ok;  // how lindelta_ctrl ends for this result
  std::vector<CycleRecord> rows;  // every row, with RunOptions::keep_rows only
};

// Never throws for a run that goes wrong once the bus is up: the error is in
// the result and the drives are stopped. Throws for bad options before that.
RunResult run(const Setup& setup, const RunOptions& opt);

}  // namespace lindelta::run
