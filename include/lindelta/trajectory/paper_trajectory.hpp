// Platform-centre trajectories with exact analytic derivatives (MODEL.md §5).
#pragma once
#include <optional>
#include <string_view>

#include "lindelta/model/types.hpp"
#include "lindelta/trajectory/point.hpp"

namespace lindelta {

// The paper's family: P(t) = c + (ρ_x t cos ωt, ρ_y t sin ωt, v_z t), t ∈ [0, duration].
struct SpiralPath {
  std::string_view name;
  Vec3 centre = Vec3::Zero();
  double rho_x = 0, rho_y = 0, v_z = 0;  // [m/s]
  double omega = 0;                      // [rad/s]
  double duration = 2.0;                 // [s]
  double payload = 0;                    // [kg] carried during this path
};

TrajectoryPoint sample(const SpiralPath& path, double t) noexcept;

// "spiral", "load-x", "load-y"; nullopt if unknown.
std::optional<SpiralPath> paper_trajectory(std::string_view name) noexcept;

}  // namespace lindelta
