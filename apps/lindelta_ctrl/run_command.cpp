// lindelta_ctrl run: move the robot along a trajectory and record the load test.
#include <fmt/format.h>

#include <csignal>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "calibration_run.hpp"
#include "command.hpp"
#include "job_options.hpp"
#include "lindelta/config/load.hpp"
#include "lindelta/controller/controller.hpp"
#include "lindelta/io/write_error.hpp"
#include "lindelta/run/exit_status.hpp"
#include "lindelta/run/output_dir.hpp"
#include "lindelta/run/run.hpp"
#include "lindelta/run/sim_fault.hpp"
#include "lindelta/trajectory/paper_trajectory.hpp"
#include "options.hpp"
#include "output_check.hpp"
#include "stop_signals.hpp"

namespace lindelta_ctrl {
namespace {

using namespace lindelta;

// Progress output must never end the run: after SIGHUP the terminal is gone.
void print_line(const std::string& s) {
  try {
    fmt::print("{}\n", s);
    std::fflush(stdout);
  } catch (...) {
  }
}

struct RunArgs {
  run::RunOptions opt;
  std::string mode, record = "all", sim_fault;
  double sim_sdo_delay = 0;
  bool force = false, no_plot = false, no_pace = false, no_rt = false;
  JobArgs job;
  CalibrationRunArgs calibration;
};

// The flags that need no config: one usage error naming the first wrong one.
void check_run_args(RunArgs& a) {
  check_job_flags(a.job);
  if (!wants_job(a.job) && a.opt.trajectory != "excitation" && a.opt.trajectory != "calibration" &&
      !paper_trajectory(a.opt.trajectory))
    throw run::StatusError(run::ExitStatus::Usage,
                           fmt::format("--trajectory: unknown trajectory {} (known: spiral, load-x, load-y, excitation, calibration)",
                                       quote_input(a.opt.trajectory)));
  check_calibration_flags(a.calibration, !wants_job(a.job) && a.opt.trajectory == "calibration", a.opt.duration);
  run::RunOptions& opt = a.opt;
  std::string why;
  opt.record = *run::parse_record_choice(a.record, why);  // checked when parsed
  if (!a.mode.empty()) opt.mode = a.mode == "csp" ? DriveMode::Csp : DriveMode::Cst;
  if (a.no_pace && opt.bus != "sim") throw run::StatusError(run::ExitStatus::Usage, "--no-pace is only for --bus sim");
  if ((!a.sim_fault.empty() || a.sim_sdo_delay > 0) && opt.bus != "sim")
    throw run::StatusError(run::ExitStatus::Usage, "--sim-fault and --sim-sdo-delay are only for --bus sim");
  opt.pace = !a.no_pace;
  opt.realtime = !a.no_rt;
  opt.sim.sdo_delay = a.sim_sdo_delay;
}

// --sim-fault, parsed before the config is read (a usage error), placed on its axis once it is.
std::unique_ptr<run::FaultInjector> parse_injector(const std::string& spec) {
  if (spec.empty()) return nullptr;
  try {
    return std::make_unique<run::FaultInjector>(run::parse_sim_fault(spec), 0.0, 0.0, canopen::AxisConfig{});
  } catch (const std::invalid_argument& e) {
    throw run::StatusError(run::ExitStatus::Usage, e.what());
  }
}

// What the run follows: a job (moves, pick-and-place), the excitation, the calibration poses, or a paper path.
void choose_motion(run::RunOptions& opt, const RunArgs& a, const Setup& setup) {
  if (wants_job(a.job)) {
    JobSpec spec = make_job(a.job, setup);
    // A law with feedback on top of the planned torque (CST) needs room for it.
    const auto law = controller::make_law(opt.mode.value_or(setup.config.mode), setup.config.gains);
    spec.options.margin = std::max(spec.options.margin, law->torque_headroom());
    run::Job job;
    job.name = spec.name;
    job.payload = spec.payload;
    job.plan = [spec](const Robot& robot, const Vec3& P0) {
      return plan_job(spec, robot, P0);
    };
    opt.job = std::move(job);
  } else if (opt.trajectory == "excitation") {
    Setup model = setup;
    if (opt.payload) model.robot.m_load = *opt.payload;
    opt.path = excitation_trajectory(model, opt.duration >= 0 ? std::optional<double>(opt.duration) : std::nullopt);
    opt.duration = -1;  // whole periods: the designed length
  } else if (opt.trajectory == "calibration") {
    opt.path = calibration_trajectory(setup, a.calibration);
  }
}

// The simulated tracker and the fault injector, run after every cycle.
void hook_cycle(run::RunOptions& opt, std::unique_ptr<run::FaultInjector>& injector,
                const std::unique_ptr<sim::Tracker>& tracker, const Setup& setup) {
  if (injector) {
    const auto k = static_cast<std::size_t>(injector->fault().axis);
    *injector = run::FaultInjector(injector->fault(), 1.0 / setup.config.cycle_rate, setup.robot.chain[k].d_max,
                                   setup.config.axis[k]);
  }
  if (!injector && !tracker) return;
  opt.hooks.on_cycle = [&injector, &tracker](const run::CycleView& v) {
    if (tracker) observe(*tracker, v);
    if (injector && v.rig && injector->tick(*v.rig, v.cycle, v.state, v.segment)) {
      print_line(fmt::format("sim-fault: {} on axis {} in cycle {}", run::to_string(injector->fault().what),
                             injector->fault().axis + 1, v.cycle));
      // An operator stop is a real signal, through the kernel, to this process.
      if (injector->fault().what == run::FaultClass::Signal) std::raise(SIGINT);
    }
  };
}

int run_cmd(const Globals& g, RunArgs a) {
  check_run_args(a);
  run::RunOptions& opt = a.opt;
  std::unique_ptr<run::FaultInjector> injector = parse_injector(a.sim_fault);
  const Setup setup = load_setup(g.config_path);
  choose_motion(opt, a, setup);
  const std::unique_ptr<sim::Tracker> tracker = simulated_tracker(setup, opt, opt.path.get());
  check_run_files(opt.out_dir, opt.bus_log, setup, a.job.moves);
  const io::DirLock out_lock = run::prepare_output_dir(opt.out_dir, a.force);  // one run per folder, for the run's life
  if (!out_lock.warning().empty()) print_line("warning: --out " + out_lock.warning());
  hook_cycle(opt, injector, tracker, setup);
  opt.stop = &stop_request();
  opt.info = print_line;
  opt.hooks.on_step = [](const std::string& p) { print_line("state: " + p); };
  // Before the bus is up run() throws what says its status (StatusError,
  // ConfigError, io::WriteError); after that every outcome is in the result.
  const run::RunResult r = run::run(setup, opt);
  print_line(run::format_report(r.report));
  print_line(record_line(opt.out_dir, r.report.rows_written));
  for (const std::string& line : calibration_outputs(tracker.get(), setup, opt)) print_line(line);
  if (injector && injector->injected_cycle() == 0)  // e.g. @approach of a job, which starts where the robot stands
    print_line(fmt::format("warning: --sim-fault {} was never injected: the run had no such phase, or not for that long",
                           a.sim_fault));
  if (!a.no_plot && r.report.rows_written > 0 && r.status != run::ExitStatus::WriteError && !stop_request().requested())
    draw_torque_plot(opt.out_dir);
  if (!r.completed) {
    try {
      fmt::print(stderr, "lindelta_ctrl run: {}\n", one_line(r.error));
    } catch (...) {
    }
  }
  return run::code(r.status);
}

// lindelta_ctrl home: bring-up, CiA 402 homing, the positions checked, the
// drives left referenced and powered off (over a real bus a later run finds
// them referenced: bring-up resets their communication, not their application).
struct HomeArgs {
  run::RunOptions opt;
  bool force = false, no_pace = false, no_rt = false;
};

int home_cmd(const Globals& g, HomeArgs a) {
  run::RunOptions& opt = a.opt;
  if (a.no_pace && opt.bus != "sim") throw run::StatusError(run::ExitStatus::Usage, "--no-pace is only for --bus sim");
  opt.home_only = true;
  opt.pace = !a.no_pace;
  opt.realtime = !a.no_rt;
  const Setup setup = load_setup(g.config_path);
  const io::DirLock out_lock = run::prepare_output_dir(opt.out_dir, a.force);  // one run per folder
  if (!out_lock.warning().empty()) print_line("warning: --out " + out_lock.warning());
  opt.stop = &stop_request();
  opt.info = print_line;
  opt.hooks.on_step = [](const std::string& p) { print_line("state: " + p); };
  const run::RunResult r = run::run(setup, opt);
  print_line(run::format_report(r.report));
  if (!r.completed) {
    try {
      fmt::print(stderr, "lindelta_ctrl home: {}\n", one_line(r.error));
    } catch (...) {
    }
  }
  return run::code(r.status);
}

}  // namespace

void add_home_command(CLI::App& app, Globals& g, Action& action) {
  auto* sub = app.add_subcommand("home", "find the drives' references (CiA 402 homing) and leave them referenced, powered off");
  auto a = std::make_shared<HomeArgs>();
  run::RunOptions& o = a->opt;
  sub->add_option("--bus", o.bus, "sim, or a SocketCAN interface (vcan0, can0)")->capture_default_str();
  sub->add_option("--out", o.out_dir, "output folder (run.csv, report.txt, report.json): new or empty, or --force")
      ->capture_default_str();
  sub->add_option("--config", g.config_path, "controller config (YAML)");
  sub->add_flag("--force", a->force, "--out may hold an earlier run's files: remove them first");
  sub->add_flag("--no-pace", a->no_pace, "sim only: run cycles back to back instead of at the cycle rate");
  sub->add_flag("--no-realtime", a->no_rt, "skip mlockall and SCHED_FIFO");
  sub->callback([&g, &action, a] { action = [&g, a] { return home_cmd(g, *a); }; });
}

void add_run_command(CLI::App& app, Globals& g, Action& action) {
  auto* sub = app.add_subcommand("run", "move the robot along a trajectory and record the load test");
  auto a = std::make_shared<RunArgs>();
  run::RunOptions& o = a->opt;
  a->job.not_with_a_job.push_back(
      sub->add_option("--trajectory", o.trajectory,
                      "spiral | load-x | load-y | excitation (for identify) | calibration (for calibrate)")
          ->capture_default_str());
  add_job_options(sub, a->job);
  add_calibration_run_options(sub, a->calibration);
  sub->add_option("--mode", a->mode, "csp | cst (default: the config's)")->check(CLI::IsMember({"csp", "cst"}));
  sub->add_option("--bus", o.bus, "sim, or a SocketCAN interface (vcan0, can0)")->capture_default_str();
  sub->add_option("--bus-log", o.bus_log,
                  "write every frame sent and received to FILE in candump log format (can-utils: log2long, "
                  "canplayer); --bus sim in its virtual time")
      ->type_name("FILE");
  sub->add_option("--out", o.out_dir, "output folder (run.csv, report.txt, report.json, torque.png): new or empty, or --force")->capture_default_str();
  a->job.not_with_a_job.push_back(
      add_number(sub, "--duration", o.duration, "path duration [s] (default: the trajectory's)", kPathDuration));
  add_number(sub, "--dwell", o.dwell, "hold the final pose this long before stopping [s]", kHoldTime)
      ->capture_default_str();
  add_number(sub, "--payload", o.payload, "payload [kg] (default: the trajectory's, else robot.payload)", kPayload);
  sub->add_option("--record", a->record, "what run.csv holds: all | path | every=N (the report sees every cycle)")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& text) {
            std::string why;
            return run::parse_record_choice(text, why) ? std::string() : why;
          },
          "all|path|every=N"));
  sub->add_option("--config", g.config_path, "controller config (YAML)");
  sub->add_flag("--force", a->force, "--out may hold an earlier run's files: remove them first");
  sub->add_flag("--no-plot", a->no_plot, "do not draw torque.png");
  sub->add_flag("--home", o.home, "home the drives (CiA 402) after bring-up, before the motion (docs/homing.md)");
  sub->add_flag("--no-pace", a->no_pace, "sim only: run cycles back to back instead of at the cycle rate");
  sub->add_flag("--no-realtime", a->no_rt, "skip mlockall and SCHED_FIFO");
  sub->add_option("--sim-fault", a->sim_fault,
                  "sim only: inject one fault, CLASS[:AXIS]@PHASE[+SECONDS]; CLASS emcy, heartbeat, silent, short-tpdo, "
                  "following, bus-off, workspace, signal; PHASE bring-up, enabling, approach, path, stop");
  add_number(sub, "--sim-sdo-delay", a->sim_sdo_delay,
             "sim only: the simulated drives answer every SDO this late, and the bring-up runs in real time [s]",
             kHoldTime);
  sub->callback([&g, &action, a] { action = [&g, a] { return run_cmd(g, *a); }; });
}

}  // namespace lindelta_ctrl
