// lindelta_ctrl plan: sample a trajectory and write its model torques (CSV).
#include <fmt/format.h>

#include <cstdio>
#include <optional>

#include "command.hpp"
#include "lindelta/config/load.hpp"
#include "lindelta/run/exit_status.hpp"
#include "lindelta/trajectory/payload.hpp"
#include "lindelta/trajectory/plan.hpp"
#include "options.hpp"

namespace lindelta_ctrl {
namespace {

using namespace lindelta;

struct PlanArgs {
  std::string trajectory, out;
  double rate = 1000.0;
  std::optional<double> duration, payload;
};

int plan(const Globals& g, const PlanArgs& a) {
  if (a.trajectory == "excitation") {
    Setup setup = load_setup(g.config_path);
    if (a.payload) setup.robot.m_load = *a.payload;
    const auto path = excitation_trajectory(setup, a.duration);
    const PlanWritten w = write_plan(setup.robot, *path, a.rate, path->duration(), a.out);
    if (w.error) {
      fmt::print(stderr, "lindelta_ctrl plan: trajectory 'excitation' fails at {}\n", w.error->message());
      return run::code(run::ExitStatus::Refused);
    }
    fmt::print("plan: {} samples of 'excitation' at {} Hz over {} s (payload {} kg; robot '{}') -> {}\n", w.samples,
               a.rate, path->duration(), setup.robot.m_load, setup.robot.name, a.out);
    fmt::print("{}", format_summary(w.summary));
    return run::code(run::ExitStatus::Ok);
  }
  const auto path_opt = paper_trajectory(a.trajectory);
  if (!path_opt)
    throw run::StatusError(run::ExitStatus::Usage,
                           fmt::format("--trajectory: unknown trajectory {} (known: spiral, load-x, load-y)",
                                       quote_input(a.trajectory)));
  SpiralPath path = *path_opt;
  Setup setup = load_setup(g.config_path);
  const EffectivePayload payload = effective_payload(a.payload, path, setup.robot.m_load);
  setup.robot.m_load = payload.kg;
  const double duration = a.duration ? *a.duration : path.duration();
  path.T = duration;
  const PlanWritten w = write_plan(setup.robot, path, a.rate, duration, a.out);
  if (w.error) {
    fmt::print(stderr, "lindelta_ctrl plan: trajectory '{}' fails at {}\n", a.trajectory, w.error->message());
    return run::code(run::ExitStatus::Refused);
  }
  fmt::print("plan: {} samples of '{}' at {} Hz over {} s (payload {} kg, {}; robot '{}') -> {}\n", w.samples,
             a.trajectory, a.rate, duration, payload.kg, payload.source, setup.robot.name, a.out);
  fmt::print("{}", format_summary(w.summary));
  return run::code(run::ExitStatus::Ok);
}

}  // namespace

void add_plan_command(CLI::App& app, Globals& g, Action& action) {
  auto* sub = app.add_subcommand("plan", "sample a trajectory and write its model torques (CSV)");
  auto a = std::make_shared<PlanArgs>();
  sub->add_option("--trajectory", a->trajectory, "spiral | load-x | load-y | excitation (for identify)")->required();
  add_number(sub, "--rate", a->rate, "sample rate [Hz]", kSampleRate)->capture_default_str();
  add_number(sub, "--duration", a->duration, "duration [s] (default: the trajectory's)", kPathDuration);
  add_number(sub, "--payload", a->payload, "payload [kg] (default: the trajectory's, else robot.payload)", kPayload);
  sub->add_option("--out", a->out, "CSV file to write")->required();
  sub->add_option("--config", g.config_path, "controller config (YAML)");
  sub->callback([&g, &action, a] { action = [&g, a] { return plan(g, *a); }; });
}

}  // namespace lindelta_ctrl
