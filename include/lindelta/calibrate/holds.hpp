// What a calibration run read at each pose, for a campaign with a measuring
// device of your own: from the run's run.csv, every stretch of the path where
// the reference stands still for at least `min_hold` seconds, and the mean of
// the slider positions the controller read over its second half (the robot
// has settled). OUT/holds.csv, written by `run --trajectory calibration`,
// becomes a MEAS.csv once the measured x,y,z of each pose are added.
#pragma once
#include <string>
#include <vector>

#include "lindelta/model/types.hpp"

namespace lindelta::calibrate {

struct Hold {
  Vec3 ref = Vec3::Zero();  // the commanded platform position [m]
  Vec3 d = Vec3::Zero();    // mean slider positions read [m]
  double t0 = 0, t1 = 0;    // the hold's motion time [s]
  int rows = 0;             // rows averaged
};

// Throws CalibrateError naming the file (and line) it cannot use.
std::vector<Hold> read_holds(const std::string& run_csv, double min_hold);

// pose,x_ref,y_ref,z_ref,d1,d2,d3,home1,home2,home3: add x,y,z and it is a MEAS.csv.
std::string holds_csv(const std::vector<Hold>& holds, const Vec3& home);

}  // namespace lindelta::calibrate
