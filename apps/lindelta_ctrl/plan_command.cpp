// lindelta_ctrl plan: sample a trajectory and write its model torques (CSV).
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <cstdio>
#include <optional>

#include "command.hpp"
#include "job_options.hpp"
#include "lindelta/trajectory/motion_summary.hpp"
#include "lindelta/config/load.hpp"
#include "lindelta/run/exit_status.hpp"
#include "lindelta/trajectory/payload.hpp"
#include "lindelta/trajectory/plan.hpp"
#include "options.hpp"
#include "output_check.hpp"
#include "stop_signals.hpp"

namespace lindelta_ctrl {
namespace {

using namespace lindelta;

struct PlanArgs {
  std::string trajectory, out, scaling;
  double rate = 1000.0;
  std::optional<double> duration, payload;
  JobArgs job;
};

// Check first: --out, --scaling and its plot may be written and are distinct
// from each other and from what the plan reads.
void check_plan_files(const PlanArgs& a, const Setup& setup) {
  std::vector<io::NamedFile> out{{"--out", a.out}};
  if (!a.scaling.empty()) {
    out.push_back({"--scaling", a.scaling});
    out.push_back({"--scaling's plot", std::filesystem::path(a.scaling).replace_extension(".png").string()});
  }
  std::vector<io::NamedFile> in = config_inputs(setup);
  if (!a.job.moves.empty()) in.push_back({"--moves", a.job.moves});
  check_outputs(out, in);
  stop_point("plan");
}

// The plan's rows into --out, or the status of why not (no file is left then).
PlanWritten write_checked(const Robot& robot, const Trajectory& path, double rate, double duration, const PlanArgs& a) {
  PlanWritten w = write_plan(robot, path, rate, duration, a.out, &stop_request().flag);
  if (w.cancelled) stop_point("plan");
  return w;
}

// --moves / --pick-place: plan the job (from its start), write the samples,
// say how long it takes, how near each limit it goes and which one governs.
int plan_job(const Globals& g, const PlanArgs& a) {
  if (!a.trajectory.empty()) throw run::StatusError(run::ExitStatus::Usage, "--trajectory and a job (--moves, --pick-place): give one");
  if (a.duration) throw run::StatusError(run::ExitStatus::Usage, "--duration is for --trajectory; a job lasts as long as its moves");
  Setup setup = load_setup(g.config_path);
  check_plan_files(a, setup);
  const JobSpec job = make_job(a.job, setup);
  const EffectivePayload payload = a.payload ? EffectivePayload{*a.payload, "--payload"}
                                   : job.payload ? EffectivePayload{*job.payload, "the moves file's"}
                                                 : EffectivePayload{setup.robot.m_load, "robot.payload"};
  setup.robot.m_load = payload.kg;
  const Vec3 start = job.start ? *job.start : job.moves.front().to;
  std::shared_ptr<const Trajectory> plan;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    plan = plan_job(job, setup.robot, start);
  } catch (const MoveError& e) {
    fmt::print(stderr, "lindelta_ctrl plan: {}: {}\n", job.name, e.what());
    return run::code(run::ExitStatus::Refused);
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const PlanWritten w = write_checked(setup.robot, *plan, a.rate, plan->duration(), a);
  if (w.error) {  // cannot happen for a checked plan; say so if it does
    fmt::print(stderr, "lindelta_ctrl plan: {} fails at {}\n", job.name, w.error->message());
    return run::code(run::ExitStatus::Refused);
  }
  // A moves file's plan, or the pick-and-place cycle planned once and repeated.
  const auto* cycle = dynamic_cast<const RepeatedCycle*>(plan.get());
  const MovePlan& moves = cycle ? cycle->cycle() : dynamic_cast<const MovePlan&>(*plan);
  const std::string what = cycle ? fmt::format("a cycle of {} moves × {}", moves.moves().size(), cycle->count())
                                 : fmt::format("{} moves", moves.moves().size());
  fmt::print("plan: {} ({}, {} from ({:.4g}, {:.4g}, {:.4g}) m), planned in {:.2f} ms; payload {} kg ({}); "
             "robot '{}'\n", job.name, to_string(job.options.profile), what, start.x(), start.y(), start.z(), ms,
             payload.kg, payload.source, setup.robot.name);
  fmt::print("{} samples at {} Hz -> {}\n", w.samples, a.rate, a.out);
  const MotionLimits& lim = job.options.limits;
  fmt::print("{}", format_motion_summary(summarize_motion(setup.robot, *plan, lim, a.rate), lim, job.cycles));
  fmt::print("{}", format_summary(w.summary));
  if (!a.scaling.empty()) {
    stop_point("plan", "the plan was written, its time scaling was not");
    write_scaling_csv(a.scaling, setup.robot, moves, lim);
    fmt::print("time scaling{}: {}\n", cycle ? " of the cycle" : "", a.scaling);
    draw_scaling_plot(a.scaling);
  }
  return run::code(run::ExitStatus::Ok);
}

int plan(const Globals& g, const PlanArgs& a) {
  check_job_flags(a.job);
  if (wants_job(a.job)) return plan_job(g, a);
  if (a.trajectory.empty())
    throw run::StatusError(run::ExitStatus::Usage, "plan needs --trajectory, --moves or --pick-place");
  if (a.trajectory == "excitation") {
    Setup setup = load_setup(g.config_path);
    check_plan_files(a, setup);
    if (a.payload) setup.robot.m_load = *a.payload;
    const auto path = excitation_trajectory(setup, a.duration);
    const PlanWritten w = write_checked(setup.robot, *path, a.rate, path->duration(), a);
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
  check_plan_files(a, setup);
  const EffectivePayload payload = effective_payload(a.payload, path, setup.robot.m_load);
  setup.robot.m_load = payload.kg;
  const double duration = a.duration ? *a.duration : path.duration();
  path.T = duration;
  const PlanWritten w = write_checked(setup.robot, path, a.rate, duration, a);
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
  const CLI::Option* trajectory =
      sub->add_option("--trajectory", a->trajectory, "spiral | load-x | load-y | excitation (for identify)");
  add_job_options(sub, a->job);
  a->job.for_a_job.push_back(
      sub->add_option("--scaling", a->scaling, "with a job: also write its time scaling (CSV) and plot it (PNG beside it)"));
  add_number(sub, "--rate", a->rate, "sample rate [Hz]", kSampleRate)->capture_default_str();
  a->job.not_with_a_job = {trajectory,
                           add_number(sub, "--duration", a->duration, "duration [s] (default: the trajectory's)", kPathDuration)};
  add_number(sub, "--payload", a->payload, "payload [kg] (default: the trajectory's, else robot.payload)", kPayload);
  sub->add_option("--out", a->out, "CSV file to write")->required();
  sub->add_option("--config", g.config_path, "controller config (YAML)");
  sub->callback([&g, &action, a] { action = [&g, a] { return plan(g, *a); }; });
}

}  // namespace lindelta_ctrl
