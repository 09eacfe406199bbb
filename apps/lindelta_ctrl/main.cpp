// lindelta_ctrl: argument parsing and wiring only; the work is in the library.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>

#include "lindelta/config/load.hpp"
#include "lindelta/trajectory/plan.hpp"
#include "lindelta/run/run.hpp"

namespace {

using namespace lindelta;

SpiralPath trajectory_or_throw(const std::string& name) {
  if (auto p = paper_trajectory(name)) return *p;
  throw std::runtime_error(fmt::format("unknown trajectory '{}' (known: spiral, load-x, load-y)", name));
}

int plan(const std::string& config_path, const std::string& name, double rate, double duration_opt,
         const std::string& out) {
  SpiralPath path = trajectory_or_throw(name);
  Setup setup = load_setup(config_path);
  setup.robot.m_load = *path.payload();  // the paper's paths name their payload
  const double duration = duration_opt >= 0 ? duration_opt : path.duration();
  path.T = duration;
  std::vector<TorqueSample> samples;
  if (auto err = plan_path(setup.robot, path, rate, duration, samples)) {
    fmt::print(stderr, "lindelta_ctrl plan: trajectory '{}' fails at {}\n", name, err->message());
    return 1;
  }
  write_plan_csv(out, samples);
  fmt::print("plan: {} samples of '{}' at {} Hz over {} s (payload {} kg, robot '{}') -> {}\n",
             samples.size(), name, rate, duration, *path.payload(), setup.robot.name, out);
  fmt::print("{}", format_summary(summarize(samples)));
  return 0;
}

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

// The plot is drawn by tools/plot_torque.py (matplotlib), found beside the
// source tree this binary was built from, or on PATH.
int plot(const std::string& dir) {
  const std::filesystem::path script = std::filesystem::path(LINDELTA_SOURCE_DIR) / "tools" / "plot_torque.py";
  // Debian's interpreter has python3-matplotlib; a python3 earlier on PATH may not.
  const char* env = std::getenv("LINDELTA_PYTHON");
  const std::string python = env && *env ? env : std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = fmt::format("'{}' '{}' '{}'", python,
                                      std::filesystem::exists(script) ? script.string() : std::string("plot_torque.py"), dir);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) fmt::print(stderr, "lindelta_ctrl plot: '{}' failed (is python3-matplotlib installed?)\n", cmd);
  return rc == 0 ? 0 : 1;
}

int run_cmd(const std::string& config_path, lindelta::run::RunOptions opt, bool do_plot) {
  const Setup setup = load_setup(config_path);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  opt.stop = &g_stop;
  opt.info = [](const std::string& s) { fmt::print("{}\n", s); };
  const lindelta::run::RunResult r = lindelta::run::run(setup, opt);
  fmt::print("{}", lindelta::run::format_report(r.report));
  fmt::print("record: {}/run.csv ({} rows), {}/report.txt, {}/report.json\n", opt.out_dir, r.rows.size(), opt.out_dir,
             opt.out_dir);
  if (do_plot && !r.rows.empty()) plot(opt.out_dir);
  if (!r.completed) {
    fmt::print(stderr, "lindelta_ctrl run: {}\n", r.error);
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lindelta_ctrl: computed-torque controller for the linear delta robot"};
  app.require_subcommand(1);
  std::string config_path = lindelta::default_config_path;
  app.add_option("--config", config_path, "controller config (YAML); it names the URDF")->capture_default_str();

  auto* plan_cmd = app.add_subcommand("plan", "sample a trajectory and write its model torques (CSV)");
  std::string trajectory, out;
  double rate = 1000.0, duration = -1.0;
  plan_cmd->add_option("--trajectory", trajectory, "spiral | load-x | load-y")->required();
  plan_cmd->add_option("--rate", rate, "sample rate [Hz]")->capture_default_str()->check(CLI::PositiveNumber);
  plan_cmd->add_option("--duration", duration, "duration [s] (default: the trajectory's)")->check(CLI::NonNegativeNumber);
  plan_cmd->add_option("--out", out, "CSV file to write")->required();
  plan_cmd->add_option("--config", config_path, "controller config (YAML)");

  auto* run_sub = app.add_subcommand("run", "move the robot along a trajectory and record the load test");
  lindelta::run::RunOptions ropt;
  std::string mode;
  bool no_plot = false, no_pace = false, no_rt = false;
  run_sub->add_option("--trajectory", ropt.trajectory, "spiral | load-x | load-y")->capture_default_str();
  run_sub->add_option("--mode", mode, "csp | cst (default: the config's)")->check(CLI::IsMember({"csp", "cst"}));
  run_sub->add_option("--bus", ropt.bus, "sim, or a SocketCAN interface (vcan0, can0)")->capture_default_str();
  run_sub->add_option("--out", ropt.out_dir, "output folder (run.csv, report.txt, report.json, torque.png)")->capture_default_str();
  run_sub->add_option("--duration", ropt.duration, "path duration [s] (default: the trajectory's)")->check(CLI::NonNegativeNumber);
  run_sub->add_option("--dwell", ropt.dwell, "hold the final pose this long before disabling [s]")->capture_default_str()->check(CLI::NonNegativeNumber);
  run_sub->add_option("--config", config_path, "controller config (YAML)");
  run_sub->add_flag("--no-plot", no_plot, "do not draw torque.png");
  run_sub->add_flag("--no-pace", no_pace, "sim only: run cycles back to back instead of at the cycle rate");
  run_sub->add_flag("--no-realtime", no_rt, "skip mlockall and SCHED_FIFO");

  auto* plot_sub = app.add_subcommand("plot", "redraw DIR/torque.png from DIR/run.csv");
  std::string plot_dir;
  plot_sub->add_option("DIR", plot_dir, "a run's output folder")->required();

  CLI11_PARSE(app, argc, argv);
  try {
    if (*plan_cmd) return plan(config_path, trajectory, rate, duration, out);
    if (*plot_sub) return plot(plot_dir);
    if (*run_sub) {
      if (!mode.empty()) ropt.mode = mode == "csp" ? DriveMode::Csp : DriveMode::Cst;
      if (no_pace && ropt.bus != "sim") throw std::invalid_argument("--no-pace is only for --bus sim");
      ropt.pace = !no_pace;
      ropt.realtime = !no_rt;
      return run_cmd(config_path, ropt, !no_plot);
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "lindelta_ctrl: {}\n", e.what());
    return 1;
  }
  return 0;
}
