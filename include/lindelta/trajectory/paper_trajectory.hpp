// The paper's demonstration paths with exact analytic derivatives (docs/model.md §11).
#pragma once
#include <optional>
#include <string_view>

#include "lindelta/model/types.hpp"
#include "lindelta/trajectory/trajectory.hpp"

namespace lindelta {

// The paper's family: P(t) = c + (ρ_x t cos ωt, ρ_y t sin ωt, v_z t), t ∈ [0, T].
struct SpiralPath final : Trajectory {
  std::string_view id;                   // "spiral", "load-x", "load-y"
  Vec3 centre = Vec3::Zero();
  double rho_x = 0, rho_y = 0, v_z = 0;  // [m/s]
  double omega = 0;                      // [rad/s]
  double T = 2.0;                        // [s] duration
  double load = 0;                       // [kg] payload carried along this path

  double duration() const noexcept override { return T; }
  TrajectoryPoint sample(double t) const noexcept override;  // t clamped to [0, T]
  std::optional<double> payload() const noexcept override { return load; }
  std::string_view name() const noexcept override { return id; }
};

// The formula itself, for any t (not clamped to the path's duration).
TrajectoryPoint sample(const SpiralPath& path, double t) noexcept;

// "spiral", "load-x", "load-y"; nullopt if unknown.
std::optional<SpiralPath> paper_trajectory(std::string_view name) noexcept;

}  // namespace lindelta
