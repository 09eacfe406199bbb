// lindelta_ctrl plot: redraw DIR/torque.png from DIR/run.csv.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "command.hpp"
#include "data_path.hpp"
#include "lindelta/config/number_text.hpp"
#include "lindelta/io/file_kind.hpp"
#include "lindelta/io/spawn.hpp"
#include "lindelta/run/exit_status.hpp"
#include "stop_signals.hpp"

namespace lindelta_ctrl {

namespace fs = std::filesystem;
using lindelta::run::ExitStatus;
using lindelta::run::StatusError;

std::string one_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (std::size_t p; (p = s.find('\n')) != std::string::npos;) s.replace(p, 1, "; ");
  return s;
}

// The plot script: $LINDELTA_PLOT_SCRIPT, else tools/plot_torque.py of the
// source tree or the installed data folder (data_path.hpp).
fs::path plot_script() {
  if (const char* env = std::getenv("LINDELTA_PLOT_SCRIPT"); env && *env) return env;
  return data_path("tools/plot_torque.py", "plot_torque.py");
}

int draw_scaling_plot(const std::string& csv) {
  const fs::path script = plot_script().parent_path() / "plot_scaling.py";
  const char* env = std::getenv("LINDELTA_PYTHON");
  const std::string python = env && *env ? env : fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  if (!fs::is_regular_file(script)) {
    fmt::print(stderr, "lindelta_ctrl plan: the plot script {} is missing: no plot drawn\n", script.string());
    return lindelta::run::code(ExitStatus::Missing);
  }
  std::fflush(stdout);  // our lines before the script's
  const lindelta::io::ProgramResult r = lindelta::io::run_program({python, script.string(), csv}, &stop_request().flag);
  stop_point("plan", "the plan and its time scaling were written, the plot was not");
  if (!r.started || r.exit_code != 0) {
    fmt::print(stderr, "lindelta_ctrl plan: {} {} failed: no plot drawn\n", python, script.string());
    return lindelta::run::code(ExitStatus::Missing);
  }
  return lindelta::run::code(ExitStatus::Ok);
}

// What the script reads and writes must be files: a FIFO as report.txt would block it forever.
void check_plot_files(const std::string& dir) {
  const fs::path d(dir);
  for (const char* name : {"run.csv", "report.txt"})
    if (lindelta::io::file_kind((d / name).string()) != lindelta::io::FileKind::Missing)
      if (const std::string why = lindelta::io::read_problem((d / name).string()); !why.empty())
        throw StatusError(ExitStatus::Usage, fmt::format("plot: {}: {}", (d / name).string(), why));
  if (const std::string why = lindelta::io::write_problem((d / "torque.png").string()); !why.empty())
    throw StatusError(ExitStatus::Usage, fmt::format("plot: {}: {}", (d / "torque.png").string(), why));
}

int draw_torque_plot(const std::string& dir) {
  const fs::path csv = fs::path(dir) / "run.csv";
  check_plot_files(dir);
  if (!fs::is_regular_file(csv))
    throw StatusError(ExitStatus::Missing,
                      fmt::format("plot: {} has no run.csv: give a run's output folder (run --out)", lindelta::quote_input(dir)));
  const fs::path script = plot_script();
  if (!fs::is_regular_file(script))
    throw StatusError(ExitStatus::Missing, fmt::format("plot: the plot script {} is missing (install lindelta, or set "
                                                       "LINDELTA_PLOT_SCRIPT)", script.string()));
  // Debian's interpreter has python3-matplotlib; a python3 earlier on PATH may not.
  const char* env = std::getenv("LINDELTA_PYTHON");
  const std::string python = env && *env ? env : fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const lindelta::io::ProgramResult r = lindelta::io::run_program({python, script.string(), dir}, &stop_request().flag);
  stop_point("plot", "the plot script was ended");
  if (!r.started)
    throw StatusError(ExitStatus::Missing, fmt::format("plot: cannot run {}: {} (install python3 and "
                                                       "python3-matplotlib)", python, std::strerror(r.error_number)));
  if (r.exit_code == 0) return lindelta::run::code(ExitStatus::Ok);
  // The script has said why on stderr, in one line: 3 a missing module, 4 an
  // unreadable run.csv, 5 torque.png not written.
  if (r.exit_code == 3 || r.exit_code == 4) return lindelta::run::code(ExitStatus::Missing);
  if (r.exit_code == 5) return lindelta::run::code(ExitStatus::WriteError);
  if (r.signal) fmt::print(stderr, "lindelta_ctrl plot: {} ended by signal {}\n", script.string(), r.signal);
  return lindelta::run::code(ExitStatus::Error);
}

void add_plot_command(CLI::App& app, Globals&, Action& action) {
  auto* sub = app.add_subcommand("plot", "redraw DIR/torque.png from DIR/run.csv");
  auto dir = std::make_shared<std::string>();
  sub->add_option("DIR", *dir, "a run's output folder")->required();
  sub->callback([&action, dir] { action = [dir] { return draw_torque_plot(*dir); }; });
}

}  // namespace lindelta_ctrl
