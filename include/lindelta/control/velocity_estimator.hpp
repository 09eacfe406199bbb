// Joint velocity from positions only (no velocity PDO at 1 kHz: it does not
// fit the bus budget with three drives). noexcept, allocation-free.
#pragma once
#include "lindelta/model/types.hpp"

namespace lindelta {

// The estimator's bandwidth as a fraction of the cycle rate: 40 Hz at 1 kHz
// (ω_n T = 2π · 0.04 ≈ 0.25, inside the tracker's stability cap of 0.3).
// Wide enough to follow the paper's 10 rad/s paths with no steady-state lag,
// narrow enough that one-count position steps stay small in ḋ; the full-run
// tolerances (tests/run/test_run.cpp) are measured with it.
inline constexpr double kEstimatorBandwidthPerRate = 0.04;

// An α-β-γ tracker (triple pole at the bandwidth), whose velocity estimate has
// no steady-state lag at constant velocity or constant acceleration.
class VelocityEstimator {
 public:
  VelocityEstimator(double dt, double bandwidth_hz) noexcept;  // bandwidth capped for stability
  // At the default bandwidth for the cycle rate (kEstimatorBandwidthPerRate).
  static VelocityEstimator for_cycle_rate(double rate_hz) noexcept {
    return VelocityEstimator(1.0 / rate_hz, kEstimatorBandwidthPerRate * rate_hz);
  }
  void reset(const Vec3& d, const Vec3& d_dot = Vec3::Zero()) noexcept;
  void update(const Vec3& d_measured) noexcept;
  const Vec3& position() const noexcept { return d_; }
  const Vec3& velocity() const noexcept { return v_; }

 private:
  double dt_, alpha_, beta_, gamma_;
  Vec3 d_ = Vec3::Zero(), v_ = Vec3::Zero(), a_ = Vec3::Zero();
};

}  // namespace lindelta
