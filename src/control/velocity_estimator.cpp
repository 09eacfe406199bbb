#include "lindelta/control/velocity_estimator.hpp"

#include <algorithm>
#include <numbers>

namespace lindelta {

VelocityEstimator::VelocityEstimator(double dt, double bandwidth_hz) noexcept : dt_(dt) {
  // Triple pole at ω_n: loop gains K1 = 3ω_n, K2 = 3ω_n², K3 = ω_n³, discretised
  // as α = K1 dt, β = K2 dt², γ = K3 dt³ / 2. The discrete tracker is stable only
  // for ω_n dt well below 1 (β < 4 − 2α): the bandwidth is capped at ω_n dt = 0.3.
  const double wn = 2.0 * std::numbers::pi * bandwidth_hz, x = std::min(wn * dt, 0.3);
  alpha_ = 3.0 * x;
  beta_ = 3.0 * x * x;
  gamma_ = 0.5 * x * x * x;
}

void VelocityEstimator::reset(const Vec3& d, const Vec3& d_dot) noexcept {
  d_ = d;
  v_ = d_dot;
  a_.setZero();
}

void VelocityEstimator::update(const Vec3& d_measured) noexcept {
  const Vec3 predicted = d_ + v_ * dt_ + a_ * (0.5 * dt_ * dt_);
  const Vec3 r = d_measured - predicted;
  d_ = predicted + alpha_ * r;
  v_ += a_ * dt_ + (beta_ / dt_) * r;
  a_ += (2.0 * gamma_ / (dt_ * dt_)) * r;
}

}  // namespace lindelta
