#include "lindelta/control/limits.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace lindelta {

void validate(const MotionLimits& l) {
  const auto check = [](const char* key, double v) {
    if (!(v > 0 && std::isfinite(v))) throw std::invalid_argument(fmt::format("motion limits: {} = {} must be finite and > 0", key, v));
  };
  check("max_velocity", l.max_velocity);
  check("max_acceleration", l.max_acceleration);
  check("max_torque", l.max_torque);
  check("approach_speed", l.approach_speed);
}

}  // namespace lindelta
