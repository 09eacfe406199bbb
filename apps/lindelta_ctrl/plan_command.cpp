// lindelta_ctrl plan: sample a trajectory and write its model torques (CSV).
#include <fmt/format.h>

#include <cstdio>
#include <stdexcept>
#include <vector>

#include "command.hpp"
#include "options.hpp"
#include "lindelta/config/load.hpp"
#include "lindelta/trajectory/plan.hpp"

namespace lindelta_ctrl {
namespace {

using namespace lindelta;

struct PlanArgs {
  std::string trajectory, out;
  double rate = 1000.0, duration = -1.0;
};

int plan(const Globals& g, const PlanArgs& a) {
  const auto path_opt = paper_trajectory(a.trajectory);
  if (!path_opt) throw std::runtime_error(fmt::format("unknown trajectory '{}' (known: spiral, load-x, load-y)", a.trajectory));
  SpiralPath path = *path_opt;
  Setup setup = load_setup(g.config_path);
  setup.robot.m_load = *path.payload();  // the paper's paths name their payload
  const double duration = a.duration >= 0 ? a.duration : path.duration();
  path.T = duration;
  std::vector<TorqueSample> samples;
  if (auto err = plan_path(setup.robot, path, a.rate, duration, samples)) {
    fmt::print(stderr, "lindelta_ctrl plan: trajectory '{}' fails at {}\n", a.trajectory, err->message());
    return 1;
  }
  write_plan_csv(a.out, samples);
  fmt::print("plan: {} samples of '{}' at {} Hz over {} s (payload {} kg, robot '{}') -> {}\n", samples.size(),
             a.trajectory, a.rate, duration, *path.payload(), setup.robot.name, a.out);
  fmt::print("{}", format_summary(summarize(samples)));
  return 0;
}

}  // namespace

void add_plan_command(CLI::App& app, Globals& g, Action& action) {
  auto* sub = app.add_subcommand("plan", "sample a trajectory and write its model torques (CSV)");
  auto a = std::make_shared<PlanArgs>();
  sub->add_option("--trajectory", a->trajectory, "spiral | load-x | load-y")->required();
  add_number(sub, "--rate", a->rate, "sample rate [Hz]", kSampleRate)->capture_default_str();
  add_number(sub, "--duration", a->duration, "duration [s] (default: the trajectory's)", kPathDuration);
  sub->add_option("--out", a->out, "CSV file to write")->required();
  sub->add_option("--config", g.config_path, "controller config (YAML)");
  sub->callback([&g, &action, a] { action = [&g, a] { return plan(g, *a); }; });
}

}  // namespace lindelta_ctrl
