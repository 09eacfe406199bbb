// lindelta_ctrl run: move the robot along a trajectory and record the load test.
#include <fmt/format.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <stdexcept>

#include "command.hpp"
#include "options.hpp"
#include "lindelta/config/load.hpp"
#include "lindelta/io/write_error.hpp"
#include "lindelta/run/exit_status.hpp"
#include "lindelta/run/output_dir.hpp"
#include "lindelta/run/run.hpp"

namespace lindelta_ctrl {
namespace {

using namespace lindelta;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

struct RunArgs {
  run::RunOptions opt;
  std::string mode, record = "all";
  bool force = false, no_plot = false, no_pace = false, no_rt = false;
};

int run_cmd(const Globals& g, RunArgs a) {
  run::RunOptions& opt = a.opt;
  std::string why;
  opt.record = *run::parse_record_choice(a.record, why);  // checked when parsed
  if (!a.mode.empty()) opt.mode = a.mode == "csp" ? DriveMode::Csp : DriveMode::Cst;
  if (a.no_pace && opt.bus != "sim") throw std::invalid_argument("--no-pace is only for --bus sim");
  opt.pace = !a.no_pace;
  opt.realtime = !a.no_rt;
  const Setup setup = load_setup(g.config_path);
  if (opt.trajectory == "excitation") {
    Setup model = setup;
    if (opt.payload) model.robot.m_load = *opt.payload;
    opt.path = excitation_trajectory(model, opt.duration >= 0 ? std::optional<double>(opt.duration) : std::nullopt);
    opt.duration = -1;  // whole periods: the designed length
  }
  run::prepare_output_dir(opt.out_dir, a.force);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  opt.stop = &g_stop;
  opt.info = [](const std::string& s) { fmt::print("{}\n", s); };
  run::RunResult r;
  try {
    r = run::run(setup, opt);
  } catch (const std::invalid_argument& e) {
    throw run::StatusError(run::ExitStatus::Usage, e.what());
  } catch (const ConfigError&) {
    throw;
  } catch (const run::StatusError&) {
    throw;
  } catch (const io::WriteError&) {
    throw;
  } catch (const std::exception& e) {  // before anything is enabled: the interface or the bring-up
    throw run::StatusError(run::ExitStatus::Bus, e.what());
  }
  fmt::print("{}", run::format_report(r.report));
  fmt::print("record: {}/run.csv ({} rows), {}/report.txt, {}/report.json\n", opt.out_dir, r.report.rows_written,
             opt.out_dir, opt.out_dir);
  if (!a.no_plot && r.report.rows_written > 0 && r.status != run::ExitStatus::WriteError) draw_torque_plot(opt.out_dir);
  if (!r.completed) fmt::print(stderr, "lindelta_ctrl run: {}\n", one_line(r.error));
  return run::code(r.status);
}

}  // namespace

void add_run_command(CLI::App& app, Globals& g, Action& action) {
  auto* sub = app.add_subcommand("run", "move the robot along a trajectory and record the load test");
  auto a = std::make_shared<RunArgs>();
  run::RunOptions& o = a->opt;
  sub->add_option("--trajectory", o.trajectory, "spiral | load-x | load-y | excitation (for identify)")->capture_default_str();
  sub->add_option("--mode", a->mode, "csp | cst (default: the config's)")->check(CLI::IsMember({"csp", "cst"}));
  sub->add_option("--bus", o.bus, "sim, or a SocketCAN interface (vcan0, can0)")->capture_default_str();
  sub->add_option("--out", o.out_dir, "output folder (run.csv, report.txt, report.json, torque.png): new or empty, or --force")->capture_default_str();
  add_number(sub, "--duration", o.duration, "path duration [s] (default: the trajectory's)", kPathDuration);
  add_number(sub, "--dwell", o.dwell, "hold the final pose this long before disabling [s]", kHoldTime)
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
  sub->add_flag("--no-pace", a->no_pace, "sim only: run cycles back to back instead of at the cycle rate");
  sub->add_flag("--no-realtime", a->no_rt, "skip mlockall and SCHED_FIFO");
  sub->callback([&g, &action, a] { action = [&g, a] { return run_cmd(g, *a); }; });
}

}  // namespace lindelta_ctrl
