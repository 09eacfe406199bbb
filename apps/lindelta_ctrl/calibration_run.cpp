#include "calibration_run.hpp"

#include <fmt/format.h>

#include "lindelta/calibrate/calibration_trajectory.hpp"
#include "lindelta/calibrate/error.hpp"
#include "lindelta/calibrate/geometry.hpp"
#include "lindelta/calibrate/holds.hpp"
#include "lindelta/calibrate/poses.hpp"
#include "lindelta/io/line_writer.hpp"
#include "lindelta/run/exit_status.hpp"
#include "options.hpp"

namespace lindelta_ctrl {

using namespace lindelta;

void add_calibration_run_options(CLI::App* sub, CalibrationRunArgs& a) {
  a.flags.push_back(add_number(sub, "--poses", a.poses, "with --trajectory calibration: how many poses to design",
                               NumberRange{7, 1000, false, false, "", true})
                        ->capture_default_str());
  a.flags.push_back(add_number(sub, "--hold", a.hold, "with --trajectory calibration: hold each pose this long [s]",
                               NumberRange{0, 600, true, false, "s"})
                        ->capture_default_str());
  a.flags.push_back(sub->add_option("--poses-file", a.poses_file,
                                    "with --trajectory calibration: visit these poses (x,y,z [m], e.g. of calibrate --poses)"));
}

void check_calibration_flags(const CalibrationRunArgs& a, bool calibration, double duration) {
  for (const CLI::Option* o : a.flags)
    if (!calibration && o->count())
      throw run::StatusError(run::ExitStatus::Usage, fmt::format("{} is for --trajectory calibration", o->get_name()));
  if (calibration && duration >= 0)
    throw run::StatusError(run::ExitStatus::Usage, "--duration: a calibration run lasts as long as its poses and holds");
  if (a.flags[0]->count() && a.flags[2]->count())
    throw run::StatusError(run::ExitStatus::Usage, "--poses and --poses-file: give one (a file says how many)");
}

std::shared_ptr<const Trajectory> calibration_trajectory(const Setup& setup, const CalibrationRunArgs& a) {
  try {
    std::vector<Vec3> poses;
    if (!a.poses_file.empty()) {
      poses = calibrate::read_poses(a.poses_file);
      fmt::print("calibration: {} poses from {}\n", poses.size(), a.poses_file);
    } else {
      const calibrate::PoseDesign d = calibrate::design_poses(setup, a.poses);
      poses = d.poses;
      fmt::print("calibration: {} poses designed for identifiability (smallest singular value {:.3f} mm per mm, condition "
                 "number {:.1f}; {} uniform poses: {:.3f}, {:.1f})\n", poses.size(), d.sigma_min, d.condition, poses.size(),
                 d.sigma_min_random, d.condition_random);
    }
    auto t = std::make_shared<const calibrate::CalibrationTrajectory>(setup.robot, poses, a.hold, setup.config.limits);
    fmt::print("calibration: each pose held {} s, {:.1f} s in all\n", a.hold, t->duration());
    return t;
  } catch (const calibrate::CalibrateError& e) {
    throw run::StatusError(run::ExitStatus::Refused, fmt::format("--trajectory calibration: {}", e.what()));
  }
}

std::unique_ptr<sim::Tracker> simulated_tracker(const Setup& setup, const run::RunOptions& opt, const Trajectory* path) {
  const auto* cal = dynamic_cast<const calibrate::CalibrationTrajectory*>(path);
  if (opt.bus != "sim" || !cal || !setup.config.sim.tracker) return nullptr;
  const ControllerConfig& c = setup.config;
  return std::make_unique<sim::Tracker>(*c.sim.tracker, c.axis, 1.0 / c.cycle_rate, c.sim.seed + 7, cal->poses().size() + 16);
}

void observe(sim::Tracker& tracker, const run::CycleView& v) noexcept {
  if (!v.rig) return;
  const std::array<std::int32_t, 3> counts{v.rig->drive(0).position_counts(), v.rig->drive(1).position_counts(),
                                           v.rig->drive(2).position_counts()};
  tracker.observe(v.rig->plant().platform(), counts, v.segment == controller::Segment::Path);
}

std::vector<std::string> calibration_outputs(const sim::Tracker* tracker, const Setup& setup, const run::RunOptions& opt) {
  const auto* cal = dynamic_cast<const calibrate::CalibrationTrajectory*>(opt.path.get());
  if (!cal) return {};
  std::vector<std::string> lines;
  const std::string run_csv = opt.out_dir + "/run.csv", holds = opt.out_dir + "/holds.csv";
  try {
    const std::vector<calibrate::Hold> h = calibrate::read_holds(run_csv, 0.8 * cal->hold());
    io::write_file(holds, calibrate::holds_csv(h, calibrate::geometry_of(setup).home));
    lines.push_back(fmt::format("holds: {} of {} poses held -> {} (the sliders read at each; add the measured x,y,z for "
                                "calibrate)", h.size(), cal->poses().size(), holds));
  } catch (const calibrate::CalibrateError& e) {
    lines.push_back(fmt::format("warning: {} not written: {}", holds, e.what()));
  }
  if (tracker) {
    const std::string meas = opt.out_dir + "/meas.csv";
    io::write_file(meas, tracker->csv());
    lines.push_back(fmt::format("tracker: {} poses measured -> {}", tracker->rows().size(), meas));
  }
  return lines;
}

}  // namespace lindelta_ctrl
