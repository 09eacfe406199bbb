// Writes a calibrated setup: the model's YAML and URDF (through
// identify::write_setup, so everything else is the model's, relative paths
// rebased) with each chain's geometry and each axis' home offset replaced:
//   URDF  rail_i <origin xyz> (its rpy kept) and <axis> so that f0_i and s_i
//         are the calibration's; link_i_tip's origin scaled to l_i (and
//         link_i's centre of mass kept at mid-length); each rail's <limit>
//         moved with its home offset, so the travel stays where it physically was;
//         platform_joint_i's origin if b_i differs (calibration keeps it as drawn);
//   YAML  axes[i].home_offset; limits.position removed (the rails' travel now
//         differs per axis and lives in the URDF).
// The result is read back with load_setup (every check the loader makes) and
// must give the geometry asked for; on any failure nothing is left behind.
#pragma once
#include <string>
#include <vector>

#include "lindelta/calibrate/geometry.hpp"
#include "lindelta/config/load.hpp"

namespace lindelta::calibrate {

struct WrittenCalibration {
  std::string yaml, urdf;
  std::vector<std::string> changes;  // "rail_1 (f0_1): …", "axes[0].home_offset: 0.3 → 0.30081 m (+0.81 mm)"
};

WrittenCalibration write_calibration(const std::string& model_yaml, const Geometry& g, const std::string& out_yaml,
                                     const std::string& header = "");

}  // namespace lindelta::calibrate
