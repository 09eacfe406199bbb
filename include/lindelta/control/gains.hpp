// Computed-torque gains: d̈_cmd = d̈_ref + Kd (ḋ_ref − ḋ) + Kp (d_ref − d), per axis.
#pragma once
#include <string>

#include "lindelta/model/types.hpp"

namespace lindelta {

struct ControlGains {
  Vec3 kp = Vec3::Constant(2500.0);  // [1/s²]
  Vec3 kd = Vec3::Constant(100.0);   // [1/s]  (kd² = 4 kp: critically damped)
};

// Throws std::invalid_argument unless every gain is finite and > 0.
void validate(const ControlGains& gains);

// Whether the computed-torque loop (CST) stays well damped at cycle rate f.
// The PD loop on the double integrator crosses over at
//   ω_c² = (kd² + √(kd⁴ + 4 kp²)) / 2,
// and the cycle adds about two periods of delay (the TPDO sampled one period
// before the cycle reads it, the torque held for the next), costing 2 ω_c / f
// of phase margin. Above 0.45 rad (26°) the run is refused: the shipped gains
// (ω_c = 103 rad/s) then need f ≥ 457 Hz; on the simulated robot they track
// to 0.4 mm at 500 Hz and leave the workspace at 250 Hz. Returns the axis
// (0..2) that fails, or -1.
inline constexpr double max_delay_phase = 0.45;  // [rad]
double crossover(double kp, double kd) noexcept;  // ω_c [rad/s]
int gains_too_fast_for(const ControlGains& gains, double rate) noexcept;
// Why, in words, with the rate the gains need (set-up path).
std::string gains_rate_problem(const ControlGains& gains, int axis, double rate);

}  // namespace lindelta
