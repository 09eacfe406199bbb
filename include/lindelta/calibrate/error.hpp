// Everything calibration refuses (a bad measurement file, poses that cannot
// identify the geometry, a fit that does not reach the measurements) is one
// of these: one line naming the file and row, or what is wrong.
#pragma once
#include <stdexcept>
#include <string>

namespace lindelta::calibrate {

class CalibrateError : public std::runtime_error {
 public:
  explicit CalibrateError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace lindelta::calibrate
