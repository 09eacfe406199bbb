// lindelta_ctrl: the subcommands are in *_command.cpp, the work in the library.
#include <fmt/format.h>

#include <cstdio>
#include <exception>

#include "command.hpp"
#include "lindelta/config/load.hpp"

int main(int argc, char** argv) {
  CLI::App app{"lindelta_ctrl: computed-torque controller for the linear delta robot"};
  app.require_subcommand(1);
  lindelta_ctrl::Globals g{lindelta::default_config_path};
  app.add_option("--config", g.config_path, "controller config (YAML); it names the URDF")->capture_default_str();
  lindelta_ctrl::Action action;
  lindelta_ctrl::add_plan_command(app, g, action);
  lindelta_ctrl::add_run_command(app, g, action);
  lindelta_ctrl::add_plot_command(app, g, action);
  CLI11_PARSE(app, argc, argv);
  try {
    return action ? action() : 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "lindelta_ctrl: {}\n", e.what());
    return 1;
  }
}
