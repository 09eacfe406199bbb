// The two control laws of a cycle (noexcept, allocation-free).
#pragma once
#include "lindelta/control/gains.hpp"
#include "lindelta/control/velocity_estimator.hpp"
#include "lindelta/model/data.hpp"
#include "lindelta/model/robot.hpp"
#include "lindelta/trajectory/torque_sample.hpp"

namespace lindelta {

// Per-axis torque clamp; returns true if any axis was clamped.
bool clamp_torque(Vec3& tau, const Vec3& tau_max) noexcept;

// CST: τ = M(d)(d̈_ref + Kd(ḋ_ref − ḋ) + Kp(d_ref − d)) + c(d, ḋ) + G(d) (+ friction),
// from the measured d, ḋ (FK through `data`), clamped to ±tau_max.
// OutOfTravel or Singular (a margin crossed, J⁻¹ still finite) are returned
// with `tau` computed: the caller decides to stop, the law still brakes.
// NonFinite, Inconsistent, or no J⁻¹ leave `tau` zero.
Status computed_torque(const Robot& robot, Data& data, const TorqueSample& ref, const Vec3& d,
                       const Vec3& d_dot, const ControlGains& gains, const Vec3& tau_max, Vec3& tau,
                       bool* clamped = nullptr) noexcept;

// CSP: the drive follows d_ref with its own loop; the model adds the feedforward
// torque offset τ(d_ref, ḋ_ref, d̈_ref), clamped to ±tau_max.
Vec3 csp_feedforward(const TorqueSample& ref, const Vec3& tau_max, bool* clamped = nullptr) noexcept;

}  // namespace lindelta
