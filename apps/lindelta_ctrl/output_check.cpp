#include "output_check.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "lindelta/io/file_kind.hpp"
#include "lindelta/run/exit_status.hpp"

namespace lindelta_ctrl {

using lindelta::run::ExitStatus;
using lindelta::run::StatusError;

void check_outputs(const std::vector<lindelta::io::NamedFile>& outputs,
                   const std::vector<lindelta::io::NamedFile>& inputs) {
  for (const lindelta::io::NamedFile& o : outputs)
    if (const std::string why = lindelta::io::write_problem(o.path); !why.empty())
      throw StatusError(ExitStatus::Usage, o.role + " " + o.path + ": " + why);
  if (const auto clash = lindelta::io::file_clash(outputs, inputs)) throw StatusError(ExitStatus::Usage, *clash);
}

std::vector<lindelta::io::NamedFile> config_inputs(const lindelta::Setup& setup) {
  const lindelta::ControllerConfig& c = setup.config;
  std::vector<lindelta::io::NamedFile> in{{"the config", c.config_path}, {"its URDF", c.urdf_path}};
  if (!c.sim.machine_setup.empty()) in.push_back({"its sim.plant", c.sim.machine_setup});
  return in;
}

void check_run_files(const std::string& out_dir, const std::string& bus_log, const lindelta::Setup& setup,
                     const std::string& moves) {
  std::vector<lindelta::io::NamedFile> in = config_inputs(setup);
  if (!moves.empty()) in.push_back({"--moves", moves});
  std::vector<lindelta::io::NamedFile> out;
  if (!bus_log.empty()) out.push_back({"--bus-log", bus_log});
  const std::filesystem::path dir(out_dir);
  for (const char* name : {"run.csv", "report.txt", "report.json", "torque.png"})
    out.push_back({"--out's", (dir / name).string()});
  check_outputs(out, in);
}

std::string record_line(const std::string& out_dir, std::uint64_t rows) {
  namespace fs = std::filesystem;
  std::string s;
  std::error_code ec;
  for (const char* name : {"run.csv", "report.txt", "report.json"}) {
    const fs::path p = fs::path(out_dir) / name;
    if (!fs::is_regular_file(p, ec)) continue;
    s += (s.empty() ? "" : ", ") + p.string();
    if (std::string_view(name) == "run.csv") s += fmt::format(" ({} rows)", rows);
  }
  return s.empty() ? fmt::format("record: nothing was written in {}", out_dir) : "record: " + s;
}

}  // namespace lindelta_ctrl
