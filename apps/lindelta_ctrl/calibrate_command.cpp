// lindelta_ctrl calibrate: fit the machine's geometry (rails, links, joint
// centres, encoder zeros) to measured platform positions and write the
// calibrated setup; or write the poses to measure.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include "command.hpp"
#include "lindelta/calibrate/calibrate.hpp"
#include "lindelta/calibrate/error.hpp"
#include "lindelta/calibrate/poses.hpp"
#include "lindelta/calibrate/validate.hpp"
#include "lindelta/calibrate/write_calibration.hpp"
#include "lindelta/config/load.hpp"
#include "lindelta/io/line_writer.hpp"
#include "lindelta/run/exit_status.hpp"
#include "options.hpp"

namespace lindelta_ctrl {
namespace {

using namespace lindelta;
using namespace lindelta::calibrate;
using run::ExitStatus;
using run::StatusError;
namespace fs = std::filesystem;

inline constexpr NumberRange kSeed{0, 4294967295.0, false, false, "", true};

struct CalibrateArgs {
  std::vector<std::string> meas;
  std::string out, frame = "external", validate;
  std::optional<int> poses;
  bool uniform = false;
  std::optional<unsigned> seed;
  const CLI::Option *frame_opt = nullptr, *validate_opt = nullptr, *uniform_opt = nullptr, *seed_opt = nullptr;
};

// The file and line of row `r.worst` of all files together.
std::string worst_row(const std::vector<MeasurementFile>& files, const Residuals& r) {
  std::size_t k = static_cast<std::size_t>(std::max(0, r.worst));
  for (const MeasurementFile& f : files) {
    if (k < f.rows.size()) return fmt::format("{}:{}", f.path, f.rows[k].line);
    k -= f.rows.size();
  }
  return "?";
}

int poses_cmd(const Globals& g, const CalibrateArgs& a) {
  if (!a.meas.empty() || a.frame_opt->count() || a.validate_opt->count())
    throw StatusError(ExitStatus::Usage, "calibrate --poses writes poses to measure: it takes no MEAS.csv, --frame or --validate");
  const Setup setup = load_setup(g.config_path);
  const unsigned seed = a.seed.value_or(1);
  const PoseDesign d = a.uniform ? uniform_poses(setup, *a.poses, seed) : design_poses(setup, *a.poses, true, seed);
  io::write_file(a.out, poses_csv(d.poses));
  if (a.uniform)
    fmt::print("poses: {} uniform over the workspace of robot '{}' (for validation); identification Jacobian: smallest "
               "singular value {:.3f} mm per mm, condition number {:.1f}\n", d.poses.size(), setup.robot.name, d.sigma_min,
               d.condition);
  else
    fmt::print("poses: {} designed for identifiability on robot '{}' (with a device frame): smallest singular value {:.3f} mm "
               "per mm, condition number {:.1f} ({} uniform poses: {:.3f}, {:.1f}); no two closer than {:.0f} mm\n",
               d.poses.size(), setup.robot.name, d.sigma_min, d.condition, d.poses.size(), d.sigma_min_random,
               d.condition_random, d.spacing * 1e3);
  fmt::print("wrote {} (x,y,z [m], in the order to visit them; run --trajectory calibration --poses-file {} visits them)\n",
             a.out, a.out);
  return run::code(ExitStatus::Ok);
}

void print_identifiability(const Calibration& c) {
  const Identifiability& id = c.ident;
  fmt::print("identification Jacobian: {} rows × {} parameters{}: rank {} (any poses: at most {}); condition number {:.1f}, "
             "smallest singular value {:.3f} mm per mm\n", 3 * c.poses, id.parameters,
             id.parameters > kGeometryParams ? " (30 of the geometry, 6 of the device frame)" : " (the geometry)", id.rank,
             id.structural_rank, id.condition, id.sigma_min);
  std::string alone;
  for (const int j : id.alone) alone += (alone.empty() ? "" : ", ") + param_name(j);
  fmt::print("  identifiable alone: {}\n", alone.empty() ? "none" : alone);
  fmt::print("  only in combination ({}):\n", id.combinations.size());
  for (const Combination& k : id.combinations) fmt::print("    {}\n", k.text());
  if (id.parameters > kGeometryParams)
    fmt::print("  the device frame ({}): only with the robot's own position and orientation (a rigid motion of both changes "
               "no measurement), and the rail directions s_i with it; fixed by convention: the base frame in which the rails "
               "lie closest to the drawing's\n", id.frame_with_robot ? "6 numbers" : "6 numbers, partly seen");
  if (id.not_excited.empty()) fmt::print("  not from these poses: none\n");
  for (const std::string& d : id.not_excited) fmt::print("  not from these poses: {}\n", d);
}

void print_fit(const Calibration& c, const std::vector<MeasurementFile>& files) {
  fmt::print("fit: Levenberg–Marquardt (Eigen), {} iterations, {} evaluations: {}\n", c.iterations, c.evaluations, c.solver);
  fmt::print("|measured − model| over {} poses: drawing{} RMS {:.4f} mm, max {:.4f} mm ({}) → calibrated RMS {:.4f} mm, "
             "max {:.4f} mm ({}); σ per coordinate {:.4f} mm\n", c.poses,
             c.mode == FrameMode::External ? " (device frame fitted alone)" : "", c.before.rms * 1e3, c.before.max * 1e3,
             worst_row(files, c.before), c.after.rms * 1e3, c.after.max * 1e3, worst_row(files, c.after), c.sigma * 1e3);
  fmt::print("{:<12} {:<46} {:>14} {:>14} {:>10} {:>10}\n", "", "", "drawing", "calibrated", "σ", "change");
  for (const Estimate& e : c.estimates) {
    const bool frame = e.name.rfind("frame", 0) == 0;
    fmt::print("{:<12} {:<46} {:>14} {:>14.6f} {:>10.6f} {:>10}\n", e.name, fmt::format("{} [{}]", e.what, e.unit),
               frame ? std::string("-") : fmt::format("{:.6f}", e.nominal), e.value, e.stddev,
               frame ? std::string("-")
                     : fmt::format("{:+.6f}", e.unit == "°" ? std::remainder(e.value - e.nominal, 360.0) : e.value - e.nominal));
  }
  for (const std::string& w : c.warnings) fmt::print("warning: {}\n", w);
}

void print_validation(const Setup& model, const Calibration& c, const std::string& path) {
  const MeasurementFile held = read_measurements(path, geometry_of(model).home);
  const PositionCheck v = check_positions(model.robot, c, held);
  fmt::print("validation on {} ({} poses not in the fit), |measured − model|: drawing RMS {:.4f} mm, max {:.4f} mm → "
             "calibrated RMS {:.4f} mm, max {:.4f} mm\n", path, v.poses, v.before.rms * 1e3, v.before.max * 1e3,
             v.after.rms * 1e3, v.after.max * 1e3);
  if (v.has_exact)
    fmt::print("  against the exact positions (x_exact..: a simulated tracker's, without noise): drawing RMS {:.4f} mm, "
               "max {:.4f} mm → calibrated RMS {:.4f} mm, max {:.4f} mm\n", v.exact_before.rms * 1e3,
               v.exact_before.max * 1e3, v.exact_after.rms * 1e3, v.exact_after.max * 1e3);
}

std::string header(const Globals& g, const CalibrateArgs& a, const Calibration& c) {
  std::string h = fmt::format("Calibrated by lindelta_ctrl calibrate from {} ({} poses, --frame {}),\n"
                              "model {}: residual RMS {:.4f} mm (drawing) -> {:.4f} mm.\n"
                              "Everything but each chain's f0, s, l, each axis' home_offset and the rails' travel\n"
                              "is the model's (docs/calibration.md).",
                              fmt::join(a.meas, ", "), c.poses, a.frame, g.config_path, c.before.rms * 1e3,
                              c.after.rms * 1e3);
  if (c.mode == FrameMode::External) {
    const Vec3 rpy = rpy_of(c.frame.R) * (180 / M_PI);
    h += fmt::format("\nThe device frame in this base frame: xyz ({:.6f}, {:.6f}, {:.6f}) m,\nrpy ({:.5f}, {:.5f}, {:.5f}) deg.",
                     c.frame.t.x(), c.frame.t.y(), c.frame.t.z(), rpy.x(), rpy.y(), rpy.z());
  }
  return h;
}

int fit_cmd(const Globals& g, const CalibrateArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  if (a.meas.empty()) throw StatusError(ExitStatus::Usage, "calibrate needs MEAS.csv files (or --poses N to write poses to measure)");
  if (a.uniform_opt->count() || a.seed_opt->count())
    throw StatusError(ExitStatus::Usage, fmt::format("{} is for --poses", a.uniform_opt->count() ? "--uniform" : "--seed"));
  const Setup model = load_setup(g.config_path);
  std::vector<MeasurementFile> files;
  for (const std::string& path : a.meas) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw StatusError(ExitStatus::Missing, fmt::format("calibrate: no such file {}", quote_input(path)));
    files.push_back(read_measurements(path, geometry_of(model).home));
  }
  if (!a.validate.empty() && !fs::is_regular_file(a.validate))
    throw StatusError(ExitStatus::Missing, fmt::format("calibrate: --validate: no such file {}", quote_input(a.validate)));
  CalibrateOptions opt;
  opt.frame = a.frame == "base" ? FrameMode::Base : FrameMode::External;
  const Calibration c = fit(model, files, opt);
  for (const MeasurementFile& f : files) fmt::print("measurements: {}: {} poses\n", f.path, f.rows.size());
  print_identifiability(c);
  print_fit(c, files);
  const WrittenCalibration w = write_calibration(g.config_path, c.geometry, a.out, header(g, a, c));
  fmt::print("wrote {} and {}; changed:\n", w.yaml, w.urdf);
  for (const std::string& ch : w.changes) fmt::print("  {}\n", ch);
  if (!a.validate.empty()) print_validation(model, c, a.validate);
  fmt::print("calibrate: {:.2f} s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return run::code(ExitStatus::Ok);
}

int calibrate_cmd(const Globals& g, const CalibrateArgs& a) {
  try {
    return a.poses ? poses_cmd(g, a) : fit_cmd(g, a);
  } catch (const CalibrateError& e) {
    throw StatusError(ExitStatus::Refused, fmt::format("calibrate: {}", e.what()));
  }
}

}  // namespace

void add_calibrate_command(CLI::App& app, Globals& g, Action& action) {
  auto* sub = app.add_subcommand(
      "calibrate", "fit the geometry (rails, links, joints, encoder zeros) to measured platform positions; write the "
                   "calibrated setup (YAML + URDF); or (--poses) write the poses to measure");
  auto a = std::make_shared<CalibrateArgs>();
  sub->add_option("MEAS.csv", a->meas, "measured poses: d1,d2,d3 (sliders as read), x,y,z (platform centre) [m]");
  sub->add_option("--out", a->out, "the calibrated setup (YAML, its URDF beside it); with --poses the poses (CSV)")->required();
  a->frame_opt = sub->add_option("--frame", a->frame, "external: positions in the device's own frame (fitted too) | base: "
                                                      "in the robot's base frame")
                     ->check(CLI::IsMember({"external", "base"}))
                     ->capture_default_str();
  a->validate_opt = sub->add_option("--validate", a->validate, "held-out measurements: position error before and after");
  add_number(sub, "--poses", a->poses, "write N poses to measure instead of calibrating",
             NumberRange{7, 1000, false, false, "", true});
  a->uniform_opt = sub->add_flag("--uniform", a->uniform, "with --poses: uniform over the workspace (for validation), not designed");
  a->seed_opt = add_number(sub, "--seed", a->seed, "with --poses: the random seed", kSeed);
  sub->add_option("--config", g.config_path, "the model's setup (YAML)");
  sub->callback([&g, &action, a] { action = [&g, a] { return calibrate_cmd(g, *a); }; });
}

}  // namespace lindelta_ctrl
