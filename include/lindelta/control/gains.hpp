// Computed-torque gains: d̈_cmd = d̈_ref + Kd (ḋ_ref − ḋ) + Kp (d_ref − d), per axis.
#pragma once
#include "lindelta/model/types.hpp"

namespace lindelta {

struct ControlGains {
  Vec3 kp = Vec3::Constant(2500.0);  // [1/s²]
  Vec3 kd = Vec3::Constant(100.0);   // [1/s]  (kd² = 4 kp: critically damped)
};

// Throws std::invalid_argument unless every gain is finite and > 0.
void validate(const ControlGains& gains);

}  // namespace lindelta
