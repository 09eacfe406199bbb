// `run --trajectory calibration`: the poses (designed, or a poses file), the
// trajectory that holds the platform at each, and on --bus sim with
// sim.tracker in the config the simulated tracker that measures them into
// OUT/meas.csv. Wiring only; the work is in lindelta::calibrate and lindelta::sim.
#pragma once
#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

#include "lindelta/config/load.hpp"
#include "lindelta/run/run.hpp"
#include "lindelta/sim/tracker.hpp"
#include "lindelta/trajectory/trajectory.hpp"

namespace lindelta_ctrl {

struct CalibrationRunArgs {
  int poses = 60;
  double hold = 2.0;
  std::string poses_file;
  std::vector<const CLI::Option*> flags;  // --poses, --hold, --poses-file: without --trajectory calibration an error
};

void add_calibration_run_options(CLI::App* sub, CalibrationRunArgs& a);
// A flag of these given with another trajectory, or --duration with this one: StatusError (usage).
void check_calibration_flags(const CalibrationRunArgs& a, bool calibration, double duration);
// Throws StatusError (refused) naming a pose or file it cannot use.
std::shared_ptr<const lindelta::Trajectory> calibration_trajectory(const lindelta::Setup& setup, const CalibrationRunArgs& a);

// The simulated tracker of a calibration run on --bus sim, if the config has sim.tracker; else null.
std::unique_ptr<lindelta::sim::Tracker> simulated_tracker(const lindelta::Setup& setup, const lindelta::run::RunOptions& opt,
                                                          const lindelta::Trajectory* path);
// Each cycle (on_cycle): the machine's true platform and the drives' counts, measured on the path's holds.
void observe(lindelta::sim::Tracker& tracker, const lindelta::run::CycleView& v) noexcept;
// After a calibration run: OUT/holds.csv (what the controller read at each
// pose, from run.csv) and, with the simulated tracker, OUT/meas.csv; the lines
// to print. Nothing for another trajectory.
std::vector<std::string> calibration_outputs(const lindelta::sim::Tracker* tracker, const lindelta::Setup& setup,
                                             const lindelta::run::RunOptions& opt);

}  // namespace lindelta_ctrl
