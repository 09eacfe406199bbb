// lindelta_ctrl: argument parsing and wiring only; the work is in the library.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <exception>

#include "lindelta/config/load.hpp"
#include "lindelta/plan.hpp"

namespace {

using namespace lindelta;

SpiralPath trajectory_or_throw(const std::string& name) {
  if (auto p = paper_trajectory(name)) return *p;
  throw std::runtime_error(fmt::format("unknown trajectory '{}' (known: spiral, load-x, load-y)", name));
}

int plan(const std::string& config_path, const std::string& name, double rate, double duration_opt,
         const std::string& out) {
  const SpiralPath path = trajectory_or_throw(name);
  Setup setup = load_setup(config_path);
  setup.robot.m_load = path.payload;  // the paper's paths name their payload
  const double duration = duration_opt >= 0 ? duration_opt : path.duration;
  std::vector<TorqueSample> samples;
  if (auto err = plan_path(setup.robot, path, rate, duration, samples)) {
    fmt::print(stderr, "lindelta_ctrl plan: trajectory '{}' fails at {}\n", name, err->message());
    return 1;
  }
  write_plan_csv(out, samples);
  fmt::print("plan: {} samples of '{}' at {} Hz over {} s (payload {} kg, robot '{}') -> {}\n",
             samples.size(), name, rate, duration, path.payload, setup.robot.name, out);
  fmt::print("{}", format_summary(summarize(samples)));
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

  CLI11_PARSE(app, argc, argv);
  try {
    if (*plan_cmd) return plan(config_path, trajectory, rate, duration, out);
  } catch (const std::exception& e) {
    fmt::print(stderr, "lindelta_ctrl: {}\n", e.what());
    return 1;
  }
  return 0;
}
