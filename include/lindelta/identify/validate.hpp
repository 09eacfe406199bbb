// How well two models predict the torque of a run neither was fitted to: per
// motor, the RMS of measured (as logged) − predicted torque, the prediction
// from the filtered measured states (observations.hpp) at every row; and the
// same difference low-passed like identification's (what a rigid model can
// explain, without the sensor noise and the drive loop's fast corrections).
#pragma once
#include <string>
#include <vector>

#include "lindelta/identify/observations.hpp"
#include "lindelta/identify/run_log.hpp"
#include "lindelta/model/robot.hpp"

namespace lindelta::identify {

struct Validation {
  Vec3 rms_before = Vec3::Zero(), rms_after = Vec3::Zero();  // [N·m]
  Vec3 rms_before_filtered = Vec3::Zero(), rms_after_filtered = Vec3::Zero();
  Vec3 rms_measured = Vec3::Zero();  // of the measured torque itself
  std::size_t samples = 0;
  double payload = 0;  // [kg] both models carried
};

// The payload both robots carry: the one the run's trajectory names, else each robot's own.
// `csv` (if not empty) receives t, tau_meas1..3, tau_before1..3, tau_after1..3 for the plot.
Validation validate(const Robot& before, const Robot& after, const RunLog& log, const FilterOptions& filter,
                    const std::string& csv = "");

}  // namespace lindelta::identify
