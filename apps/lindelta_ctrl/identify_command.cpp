// lindelta_ctrl identify: fit masses, inertias and friction to run logs and
// write the identified setup; and the excitation trajectory for plan and run.
#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "command.hpp"
#include "lindelta/config/load.hpp"
#include "lindelta/identify/error.hpp"
#include "lindelta/identify/excitation.hpp"
#include "lindelta/identify/identify.hpp"
#include "lindelta/identify/validate.hpp"
#include "lindelta/identify/write_setup.hpp"
#include "lindelta/io/spawn.hpp"
#include "lindelta/io/staged_files.hpp"
#include "lindelta/io/write_error.hpp"
#include "lindelta/run/exit_status.hpp"
#include "options.hpp"
#include "output_check.hpp"
#include "stop_signals.hpp"

namespace lindelta_ctrl {
namespace {

using namespace lindelta;
using run::ExitStatus;
using run::StatusError;
namespace fs = std::filesystem;

struct IdentifyArgs {
  std::vector<std::string> runs;
  std::string out, validate;
  bool payload_only = false, no_plot = false;
  std::optional<double> payload;
  double cutoff = 20.0;
};

identify::RunLog read_log(const std::string& dir) {
  const fs::path p(dir);
  std::error_code ec;
  if (!fs::is_regular_file(fs::is_directory(p, ec) ? p / "run.csv" : p, ec))
    throw StatusError(ExitStatus::Missing, fmt::format("identify: {} has no run.csv: give a run's output folder (run --out)",
                                                       quote_input(dir)));
  return identify::read_run_log(dir);
}

std::string value(double v, const std::string& unit) { return fmt::format("{:.6g} {}", v, unit); }

// The figure of --validate, by tools/plot_identification.py (beside plot_torque.py).
void draw(const std::string& csv, const std::string& png, const std::string& title) {
  const char* env = std::getenv("LINDELTA_PYTHON");
  const std::string python = env && *env ? env : fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const fs::path script = fs::path(plot_script()).parent_path() / "plot_identification.py";
  const io::ProgramResult r = io::run_program({python, script.string(), csv, png, title}, &stop_request().flag);
  stop_point("identify", "the setup and the validation record were written, the plot was not");
  if (!r.started || r.exit_code != 0)
    fmt::print(stderr, "lindelta_ctrl identify: the plot {} was not drawn ({} {})\n", png, script.string(),
               r.started ? fmt::format("exited {}", r.exit_code) : std::string(std::strerror(r.error_number)));
}

// The files identify writes: ID.yaml, ID.urdf and, with --validate, ID-validate.csv / .png.
struct IdentifyFiles {
  std::string yaml, urdf, csv, png;
  explicit IdentifyFiles(const IdentifyArgs& a) : yaml(a.out), urdf(fs::path(a.out).replace_extension(".urdf").string()) {
    const fs::path stem = fs::path(a.out).replace_extension("");
    if (!a.validate.empty()) csv = stem.string() + "-validate.csv", png = stem.string() + "-validate.png";
  }
};

// Check first: the outputs may be written, clash with nothing the command reads, and their folder takes files.
void check_identify_files(const IdentifyArgs& a, const IdentifyFiles& f, const Setup& model) {
  std::vector<io::NamedFile> out{{"--out", f.yaml}, {"--out's URDF", f.urdf}};
  if (!f.csv.empty()) out.insert(out.end(), {{"--validate's record", f.csv}, {"--validate's plot", f.png}});
  std::vector<io::NamedFile> in = config_inputs(model);
  std::vector<std::string> dirs = a.runs;
  if (!a.validate.empty()) dirs.push_back(a.validate);
  for (const std::string& d : dirs)
    for (const char* name : {"run.csv", "report.json"}) in.push_back({"the run", (fs::path(d) / name).string()});
  check_outputs(out, in);
  io::check_writable(f.yaml);  // a read-only or full file system: exit 8 before any work
}

void print_fit(const std::vector<identify::RunLog>& logs, const identify::Identification& id,
               const identify::IdentifyOptions& opt, bool payload_only) {
  for (std::size_t r = 0; r < logs.size(); ++r)
    fmt::print("run {}: {} rows, {:.4g} s period, payload {} kg\n", logs[r].path, logs[r].rows.size(), logs[r].period,
               id.run_payloads[r]);
  fmt::print("samples: {} (regressor and torque filtered at {} Hz, positions at {} Hz)\n", id.samples,
             opt.filter.cutoff_hz, opt.filter.state_cutoff_hz);
  fmt::print("regressor: rank {} of {}, condition number {:.1f} (columns scaled by the parameters' expected size)\n",
             id.base.rank, id.base.n, id.base.condition);
  if (!payload_only)
    fmt::print("base parameters: all {} identifiable alone (the platform's mass is m_p, each run's payload known)\n",
               id.base.alone.size());
  fmt::print("{:<8} {:>14} {:>14} {:>12} {:>9}\n", "", "model", "identified", "std dev", "rel. std");
  for (const identify::Estimate& e : id.estimates)
    fmt::print("{:<8} {:>14} {:>14} {:>12.3g} {:>8.2f} %{}\n", e.name, value(e.prior, e.unit), value(e.value, e.unit),
               e.stddev, 100 * e.rel_stddev, e.at_bound ? "  (at its bound: not supported by the data)" : "");
  fmt::print("filtered torque, rms(measured − predicted) per motor: model {:.4f} {:.4f} {:.4f} → identified {:.4f} {:.4f} "
             "{:.4f} N·m\n",
             id.rms_model[0], id.rms_model[1], id.rms_model[2], id.rms_identified[0], id.rms_identified[1],
             id.rms_identified[2]);
}

void print_validation(const identify::RunLog& vlog, const identify::Validation& v, const std::string& csv) {
  fmt::print("validation on {} ({} samples, payload {} kg), rms(measured − predicted) per motor [N·m]:\n", vlog.path,
             v.samples, v.payload);
  for (int i = 0; i < 3; ++i)
    fmt::print("  motor {}: model {:.4f} → identified {:.4f}   (filtered {:.4f} → {:.4f}; rms of the torque {:.4f})\n",
               i + 1, v.rms_before[i], v.rms_after[i], v.rms_before_filtered[i], v.rms_after_filtered[i],
               v.rms_measured[i]);
  fmt::print("validation record: {}\n", csv);
}

// Check first, write last: every refusal (a bad log, a run that never moved,
// a stop) comes before any file has its name; the files are committed together.
int identify_run(const Globals& g, const IdentifyArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const Setup model = load_setup(g.config_path);
  const IdentifyFiles files(a);
  check_identify_files(a, files, model);
  std::vector<identify::RunLog> logs;
  for (const std::string& dir : a.runs) logs.push_back(read_log(dir));
  std::optional<identify::RunLog> vlog;
  if (!a.validate.empty()) vlog = read_log(a.validate);
  stop_point("identify");
  identify::IdentifyOptions opt;
  opt.payload_only = a.payload_only;
  opt.payload = a.payload;
  opt.filter.cutoff_hz = a.cutoff;
  const identify::Identification id = identify::fit(model.robot, logs, opt);
  print_fit(logs, id, opt, a.payload_only);
  stop_point("identify");
  io::StagedFiles staged;
  const identify::WrittenSetup w = identify::stage_setup(
      g.config_path, id.robot, files.yaml, staged,
      fmt::format("Identified by lindelta_ctrl identify from {} run(s) ({}), model {}.\nEverything but the masses, "
                  "inertias, friction{} is {}'s.",
                  logs.size(), fmt::join(a.runs, ", "), g.config_path, a.payload_only ? " and payload" : "",
                  g.config_path));
  std::optional<identify::Validation> v;
  if (vlog) {
    try {
      v = identify::validate(model.robot, w.robot, *vlog, opt.filter, staged.add(files.csv));
    } catch (const io::WriteError& e) {  // it wrote FILE.tmp: name the file
      throw io::WriteError(files.csv, e.error_number(), e.reason());
    }
  }
  stop_point("identify");
  staged.commit();
  fmt::print("wrote {} and {}; changed:\n", w.yaml, w.urdf);
  for (const std::string& c : w.changes) fmt::print("  {}\n", c);
  if (v) {
    print_validation(*vlog, *v, files.csv);
    std::fflush(stdout);  // our lines before the script's
    if (!a.no_plot) draw(files.csv, files.png, fmt::format("{}: measured vs predicted torque, before and after identification", vlog->path));
  }
  fmt::print("identify: {:.2f} s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return run::code(ExitStatus::Ok);
}

// A log or a fit identification refuses: one line, status Refused, no model written.
int identify_cmd(const Globals& g, const IdentifyArgs& a) {
  try {
    return identify_run(g, a);
  } catch (const identify::IdentifyError& e) {
    throw StatusError(ExitStatus::Refused, fmt::format("identify: {}", e.what()));
  }
}

}  // namespace

std::shared_ptr<const FourierTrajectory> excitation_trajectory(const Setup& setup, std::optional<double> duration) {
  identify::ExcitationOptions o;
  if (duration) o.duration = *duration;
  Vec3 tau_max;
  for (int i = 0; i < 3; ++i) tau_max[i] = std::min(setup.config.axis[i].max_torque, setup.config.limits.max_torque[i]);
  try {
    const identify::Excitation ex = identify::design_excitation(setup.robot, setup.config.limits, tau_max,
                                                                setup.config.cycle_rate, o);
    fmt::print("excitation: {} harmonics of {} s over {} s, regressor condition number {:.1f}\n",
               ex.trajectory.harmonics, ex.trajectory.period, ex.trajectory.duration(), ex.condition);
    return std::make_shared<const FourierTrajectory>(ex.trajectory);
  } catch (const identify::IdentifyError& e) {
    throw StatusError(ExitStatus::Refused, e.what());
  }
}

void add_identify_command(CLI::App& app, Globals& g, Action& action) {
  auto* sub = app.add_subcommand(
      "identify", "fit masses, rotor inertias and friction to run logs; write the identified setup (YAML + URDF)");
  auto a = std::make_shared<IdentifyArgs>();
  sub->add_option("RUN_DIR", a->runs, "output folders of lindelta_ctrl run (e.g. of --trajectory excitation)")
      ->required();
  sub->add_option("--out", a->out, "the identified setup to write (YAML; its URDF beside it)")->required();
  sub->add_option("--validate", a->validate, "a run on another path: RMS of measured − predicted torque before and after");
  sub->add_flag("--payload-only", a->payload_only, "fit only the payload (e.g. after a gripper change)");
  add_number(sub, "--payload", a->payload, "payload of every run [kg] (default: each run's report, else robot.payload)",
             kPayload);
  add_number(sub, "--cutoff", a->cutoff, "low-pass cut-off of the regressor and torque [Hz]", kFilterCutoff)
      ->capture_default_str();
  sub->add_option("--config", g.config_path, "the model's setup (YAML)");
  sub->add_flag("--no-plot", a->no_plot, "with --validate: do not draw the figure");
  sub->callback([&g, &action, a] { action = [&g, a] { return identify_cmd(g, *a); }; });
}

}  // namespace lindelta_ctrl
