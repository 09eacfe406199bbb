#include "lindelta/trajectory/limits.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace lindelta {

void validate(const MotionLimits& l) {
  const auto check = [](const char* key, double v) {
    if (!(v > 0 && std::isfinite(v)))
      throw std::invalid_argument(fmt::format("motion limits: {} = {} must be finite and > 0", key, v));
  };
  for (int i = 0; i < 3; ++i) check(i == 0 ? "max_torque[0]" : i == 1 ? "max_torque[1]" : "max_torque[2]", l.max_torque[i]);
  check("max_velocity", l.max_velocity);
  check("max_acceleration", l.max_acceleration);
  check("approach_speed", l.approach_speed);
}

MotionLimits inside(const MotionLimits& l, double margin) noexcept {
  MotionLimits s = l;
  s.max_torque *= 1 - margin;
  s.max_velocity *= 1 - margin;
  s.max_acceleration *= 1 - margin;
  return s;
}

}  // namespace lindelta
