// MEAS.csv: one measured pose a row, found by column name (others ignored):
//   d1,d2,d3   the slider positions as the controller read them [m], its
//              config's home_offset applied
//   x,y,z      the platform centre as the measuring device saw it [m], in its
//              own frame (--frame external) or the robot's base frame (--frame base)
//   home1..3   optional: the home offsets the reading applied [m] (default:
//              the config's), so that a file recorded with another setup of
//              the same machine (e.g. after calibration) reads the same
//   x_exact..  optional, ignored by the fit: a simulated tracker's positions
//              without noise, which --validate also compares with
// Every refusal names the file and the row (its line): a missing column, a
// value that is not a finite number, a row with too few fields.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lindelta/model/types.hpp"

namespace lindelta::calibrate {

struct Measurement {
  Vec3 rho = Vec3::Zero();        // encoder readings: d − home [m]
  Vec3 m = Vec3::Zero();          // measured platform centre [m]
  std::optional<Vec3> exact;      // x_exact.. if the file has them
  int line = 0;                   // 1-based line in its file
  int file = 0;                   // index of its file
};

struct MeasurementFile {
  std::string path;
  std::vector<Measurement> rows;
  bool has_exact = false;
  bool has_home = false;
};

// `config_home`: the home offsets the controller applied unless the file says.
MeasurementFile parse_measurements(std::string_view text, const std::string& path, const Vec3& config_home);
MeasurementFile read_measurements(const std::string& path, const Vec3& config_home);

// "meas.csv:17" for messages.
std::string where(const std::vector<MeasurementFile>& files, const Measurement& m);

}  // namespace lindelta::calibrate
