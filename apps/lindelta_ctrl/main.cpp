// lindelta_ctrl: the subcommands are in *_command.cpp, the work in the library.
// Every way out is one line on stderr and a status of run/exit_status.hpp.
#include <fmt/format.h>

#include <cstdio>
#include <exception>

#include "command.hpp"
#ifdef LINDELTA_WITH_PINOCCHIO_ENGINE
#include "lindelta/sim/pinocchio_plant.hpp"
#endif
#include "lindelta/config/load.hpp"
#include "lindelta/io/write_error.hpp"
#include "lindelta/run/exit_status.hpp"
#include "options.hpp"
#include "stop_signals.hpp"

using lindelta::run::code;
using lindelta::run::ExitStatus;

int main(int argc, char** argv) {
  lindelta_ctrl::install_stop_handlers();  // first: a signal in the first milliseconds is a controlled stop too
#ifdef LINDELTA_WITH_PINOCCHIO_ENGINE
  lindelta::sim::use_pinocchio_engine();  // sim.engine: pinocchio
#endif
  CLI::App app{"lindelta_ctrl: computed-torque controller for the linear delta robot"};
  app.require_subcommand(0, 1);  // an unknown word is then named ("not expected: foo")
  app.footer(lindelta::run::exit_status_table());
  lindelta_ctrl::Globals g{lindelta::default_config_path};
  app.add_option("--config", g.config_path, "controller config (YAML); it names the URDF")->capture_default_str();
  lindelta_ctrl::Action action;
  lindelta_ctrl::add_plan_command(app, g, action);
  lindelta_ctrl::add_run_command(app, g, action);
  lindelta_ctrl::add_home_command(app, g, action);
  lindelta_ctrl::add_plot_command(app, g, action);
  lindelta_ctrl::add_identify_command(app, g, action);
  lindelta_ctrl::add_calibrate_command(app, g, action);
  lindelta_ctrl::add_check_rt_command(app, g, action);
  lindelta_ctrl::add_serve_command(app, g, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    fmt::print(stderr, "lindelta_ctrl: {} (see lindelta_ctrl --help)\n", lindelta_ctrl::one_line(lindelta_ctrl::parse_problem(app, e)));
    return code(ExitStatus::Usage);
  }
  try {
    lindelta_ctrl::reject_empty_values(app);
  } catch (const lindelta::run::StatusError& e) {
    fmt::print(stderr, "lindelta_ctrl: {} (see lindelta_ctrl --help)\n", e.what());
    return code(e.status());
  }
  if (!action) {
    fmt::print(stderr, "lindelta_ctrl: a subcommand is required: plan, run, plot, identify, calibrate, check-rt, home or serve (see lindelta_ctrl --help)\n");
    return code(ExitStatus::Usage);
  }
  try {
    return action();
  } catch (const lindelta::run::StatusError& e) {
    fmt::print(stderr, "lindelta_ctrl: {}\n", lindelta_ctrl::one_line(e.what()));
    return code(e.status());
  } catch (const lindelta::io::WriteError& e) {
    fmt::print(stderr, "lindelta_ctrl: cannot write {}\n", lindelta_ctrl::one_line(e.what()));
    return code(ExitStatus::WriteError);
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "lindelta_ctrl: out of memory\n");
    return code(ExitStatus::Error);
  } catch (const lindelta::Error& e) {  // any other of lindelta's: its kind gives the status
    fmt::print(stderr, "lindelta_ctrl: {}\n", lindelta_ctrl::one_line(e.what()));
    return code(lindelta::run::status_of(e.kind()));
  } catch (const std::exception& e) {
    fmt::print(stderr, "lindelta_ctrl: {}\n", lindelta_ctrl::one_line(e.what()));
    return code(ExitStatus::Error);
  }
}
