// A periodic platform trajectory, a finite Fourier series per axis (the usual
// excitation for identification):
//   P(t) = c + Σ_{k=1..K} a_k sin(kωt) + b_k (cos(kωt) − 1),  ω = 2π / period,
// that starts at rest at c (Σ k a_k = 0, Σ k² b_k = 0: with_rest_start) and,
// lasting whole periods, ends there at rest too. Exact derivatives.
#pragma once
#include <array>

#include "lindelta/model/types.hpp"
#include "lindelta/trajectory/trajectory.hpp"

namespace lindelta {

struct FourierTrajectory final : Trajectory {
  static constexpr int kMaxHarmonics = 8;
  Vec3 centre = Vec3::Zero();
  double period = 5.0;  // [s] of the fundamental
  int harmonics = 0;    // K ≤ kMaxHarmonics
  std::array<Vec3, kMaxHarmonics> a{}, b{};  // [m] per harmonic k = 1..K at index k − 1
  double T = 10.0;      // [s] duration (whole periods for a rest-to-rest run)

  double duration() const noexcept override { return T; }
  TrajectoryPoint sample(double t) const noexcept override;  // t clamped to [0, T]
  std::string_view name() const noexcept override { return "excitation"; }
};

// Sets a_1 and b_1 so that the trajectory starts (and, periodic, ends) at rest.
void with_rest_start(FourierTrajectory& f) noexcept;

}  // namespace lindelta
