// `lindelta_ctrl run`: bring up the bus and the drives, read where the robot
// is, plan and check the whole commanded motion (while the cycle keeps the bus
// alive), enable, run it in a fixed-rate loop around controller::Controller,
// stop at a confirmed standstill and take the power off, and write
// DIR/run.csv, DIR/report.txt and DIR/report.json. The states are the
// controller's lifecycle (controller/lifecycle.hpp); before it runs, the run
// goes through its own set-up steps (RunStep). A stop request (a signal) is
// honoured in every one of them.
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lindelta/config/load.hpp"
#include "lindelta/controller/lifecycle.hpp"
#include "lindelta/run/exit_status.hpp"
#include "lindelta/run/record.hpp"
#include "lindelta/run/report.hpp"
#include "lindelta/run/stop_request.hpp"
#include "lindelta/sim/rig.hpp"
#include "lindelta/trajectory/trajectory.hpp"

namespace lindelta::run {

using controller::Cause;
using controller::LifecycleState;
using controller::Segment;
using controller::to_string;

// The run's own steps before the controller's lifecycle takes over.
enum class RunStep : std::uint8_t { BringUp, Start, ReadingStart, Planning, Lifecycle, Homing };
const char* to_string(RunStep s) noexcept;

// What on_cycle sees.
struct CycleView {
  std::uint64_t cycle = 0;
  double t = 0;                  // motion time
  sim::Rig* rig = nullptr;       // null unless the bus is "sim"
  LifecycleState state = LifecycleState::Unconfigured;  // after the cycle
  Segment segment = Segment::Hold;  // the cycle's record segment
};

// The user's own job instead of a paper trajectory: planned once the robot's
// pose P0 is known (a move list from P0, pick-and-place cycles), with the
// robot carrying the run's payload, on the planning thread. plan may throw:
// the run then refuses to move, naming what failed.
struct Job {
  std::string name;               // for messages and the report: "moves tray.yaml"
  std::optional<double> payload;  // [kg] the job's own (a moves file's); --payload wins
  std::function<std::shared_ptr<const Trajectory>(const Robot& robot, const Vec3& P0)> plan;
};

// --bus sim only.
struct SimOptions {
  Vec3 start{0.0, 0.0, -0.85};  // where the simulated robot stands at power-on
  // The simulated drives answer every SDO this late [s], and a paced run's
  // bring-up then takes real time (to reach it with a signal).
  double sdo_delay = 0;
};

// For tests and fault injection, never set by the command line's own flags.
struct RunHooks {
  bool keep_rows = false;  // RunResult::rows holds every row (memory grows)
  // After every cycle (after the simulated drives and robot moved on).
  std::function<void(const CycleView&)> on_cycle;
  // On entering each set-up step and lifecycle state ("bring-up", "planning",
  // "enabling", ...), from the control thread.
  std::function<void(const std::string&)> on_step;
};

struct RunOptions {
  std::string trajectory = "load-x";
  // If set, the path to run (e.g. a designed excitation) instead of the named one.
  std::shared_ptr<const Trajectory> path;
  std::optional<Job> job;           // instead of `trajectory` and `path`
  std::optional<canopen::DriveMode> mode;  // default: the config's
  std::string bus = "sim";          // "sim" or a SocketCAN interface (vcan0, can0)
  std::string bus_log;              // every frame sent and received, in candump log format ("": none; run/bus_log_file.hpp)
  std::string out_dir = "out";
  double duration = -1;             // path duration [s]; < 0: the trajectory's own
  double dwell = 0.1;               // hold the final pose this long before stopping [s]
  std::optional<double> payload;    // [kg]; default: the trajectory's, else robot.payload
  RecordChoice record;              // which rows go to run.csv (the report sees every row)
  bool pace = true;                 // absolute-time sleeps at the cycle rate (sim may run unpaced)
  bool realtime = true;             // mlockall + SCHED_FIFO when permitted
  // CiA 402 homing after bring-up (docs/homing.md): `home` before the motion
  // (run --home); `home_only`: home, leave the drives referenced and powered
  // off, no motion (lindelta_ctrl home). Without either, an axis with an
  // incremental encoder that is not referenced refuses the run (exit 5).
  bool home = false;
  bool home_only = false;
  const StopRequest* stop = nullptr;  // set (e.g. by a signal handler) to stop the run in any step
  std::function<void(const std::string&)> info;  // progress lines (default: none)
  SimOptions sim;
  RunHooks hooks;
};

struct RunResult {
  bool completed = false;  // the motion ran to its end and the drives were released
  bool moved = false;      // a drive was enabled
  std::string error;       // why not completed ("" if it did)
  LifecycleState final_state = LifecycleState::Unconfigured;  // Released, Faulted or Aborted
  Cause cause = Cause::None;  // why it ended (Completed for a completed run)
  int signal = 0;             // the operator's signal, if one stopped it
  RunReport report;
  ExitStatus status = ExitStatus::Ok;  // how lindelta_ctrl ends for this result
  std::vector<CycleRecord> rows;  // every row, with RunHooks::keep_rows only
};

// Never throws for a run that goes wrong once the bus is up: the error is in
// the result and the drives are stopped. Before that it throws StatusError
// (Usage for bad options, Bus for the interface) or ConfigError.
RunResult run(const Setup& setup, const RunOptions& opt);

// The documented exit status of a run: Ok (completed), OperatorStop (a signal,
// in any step), Bus (bring-up failed), Refused (nothing enabled: a drive in
// fault, outside travel, the motion fails a check), WriteError (the record),
// FaultStop (stopped by a fault once enabling began).
ExitStatus exit_status(const RunResult& r) noexcept;

}  // namespace lindelta::run
