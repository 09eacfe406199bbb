// lindelta_ctrl's subcommands: each file adds one to the CLI11 app and, when it
// is the one given, sets the action main() runs. Argument parsing and wiring
// only; the work is in the library.
#pragma once
#include <CLI/CLI.hpp>

#include "lindelta/config/load.hpp"
#include "lindelta/trajectory/fourier_trajectory.hpp"

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace lindelta_ctrl {

struct Globals {
  std::string config_path;  // --config, default lindelta::default_config_path
};

using Action = std::function<int()>;

void add_plan_command(CLI::App& app, Globals& g, Action& action);
void add_run_command(CLI::App& app, Globals& g, Action& action);
void add_home_command(CLI::App& app, Globals& g, Action& action);
void add_plot_command(CLI::App& app, Globals& g, Action& action);
void add_identify_command(CLI::App& app, Globals& g, Action& action);
void add_calibrate_command(CLI::App& app, Globals& g, Action& action);
void add_check_rt_command(CLI::App& app, Globals& g, Action& action);
void add_serve_command(CLI::App& app, Globals& g, Action& action);

// `--trajectory excitation` of plan and run: designed for the setup's model and
// limits (identify/excitation.hpp), its condition number printed.
std::shared_ptr<const lindelta::FourierTrajectory> excitation_trajectory(const lindelta::Setup& setup,
                                                                          std::optional<double> duration);

// tools/plot_torque.py of this build or installation (the other scripts lie beside it).
std::filesystem::path plot_script();

// A message as one line (newlines become "; "), for stderr.
std::string one_line(std::string s);

// Draws DIR/torque.png from DIR/run.csv; 0 on success.
int draw_torque_plot(const std::string& dir);
// Draws FILE.png from a plan's time-scaling CSV (tools/plot_scaling.py); 0 on success.
int draw_scaling_plot(const std::string& csv);

}  // namespace lindelta_ctrl
