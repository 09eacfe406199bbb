// `lindelta_ctrl run --trajectory calibration`: the platform held still at
// each pose in turn for `hold` seconds (for the measuring device), moving
// between them rest to rest along straight lines with quintic timing, each
// move as slow as keeps the sliders within `share` of the speed and
// acceleration limits. Starts and ends at rest at the first and last pose.
#pragma once
#include <string>
#include <vector>

#include "lindelta/trajectory/limits.hpp"
#include "lindelta/model/robot.hpp"
#include "lindelta/trajectory/trajectory.hpp"

namespace lindelta::calibrate {

class CalibrationTrajectory final : public Trajectory {
 public:
  // Throws CalibrateError naming a pose the robot cannot reach.
  CalibrationTrajectory(const Robot& robot, std::vector<Vec3> poses, double hold, const MotionLimits& limits,
                        double share = 0.5);

  double duration() const noexcept override { return duration_; }
  TrajectoryPoint sample(double t) const noexcept override;
  std::string_view name() const noexcept override { return "calibration"; }
  std::string part(double t) const override;  // "pose 3 of 60 (x, y, z)" or "move to pose 4"

  const std::vector<Vec3>& poses() const noexcept { return poses_; }
  double hold() const noexcept { return hold_; }
  // [start, end] of the hold at pose k.
  double hold_start(std::size_t k) const noexcept { return start_[2 * k]; }

 private:
  std::size_t segment(double t) const noexcept;  // 2k: hold at k, 2k+1: move k → k+1
  std::vector<Vec3> poses_;
  std::vector<double> start_;  // start time of each segment
  std::vector<double> move_;   // duration of move k → k+1
  double hold_, duration_ = 0;
};

}  // namespace lindelta::calibrate
