// Held-out measurements: how far the platform is from where a model puts it,
// before and after calibration, in the device's frame.
#pragma once
#include "lindelta/calibrate/calibrate.hpp"

namespace lindelta::calibrate {

struct PositionCheck {
  std::size_t poses = 0;
  Residuals before, after;              // |measured − model|
  bool has_exact = false;
  Residuals exact_before, exact_after;  // |exact − model| (a simulated tracker's noise-free columns)
};

// Model positions: FK of each row's readings with the drawing (mapped by
// frame_nominal) and with the calibration (mapped by frame).
PositionCheck check_positions(const Robot& robot, const Calibration& cal, const MeasurementFile& held);

}  // namespace lindelta::calibrate
