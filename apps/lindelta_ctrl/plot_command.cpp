// lindelta_ctrl plot: redraw DIR/torque.png from DIR/run.csv.
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "command.hpp"

namespace lindelta_ctrl {

std::string one_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (std::size_t p; (p = s.find('\n')) != std::string::npos;) s.replace(p, 1, "; ");
  return s;
}

// The plot is drawn by tools/plot_torque.py (matplotlib), found beside the
// source tree this binary was built from, or on PATH.
int draw_torque_plot(const std::string& dir) {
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

void add_plot_command(CLI::App& app, Globals&, Action& action) {
  auto* sub = app.add_subcommand("plot", "redraw DIR/torque.png from DIR/run.csv");
  auto dir = std::make_shared<std::string>();
  sub->add_option("DIR", *dir, "a run's output folder")->required();
  sub->callback([&action, dir] { action = [dir] { return draw_torque_plot(*dir); }; });
}

}  // namespace lindelta_ctrl
