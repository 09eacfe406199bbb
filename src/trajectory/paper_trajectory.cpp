#include "lindelta/trajectory/paper_trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace lindelta {

TrajectoryPoint sample(const SpiralPath& path, double t) noexcept {
  const double w = path.omega, c = std::cos(w * t), s = std::sin(w * t);
  TrajectoryPoint pt;
  pt.t = t;
  // x = ρx t cos ωt, y = ρy t sin ωt, z = z0 + v_z t
  pt.p = path.centre + Vec3(path.rho_x * t * c, path.rho_y * t * s, path.v_z * t);
  pt.v = Vec3(path.rho_x * (c - w * t * s), path.rho_y * (s + w * t * c), path.v_z);
  pt.a = Vec3(path.rho_x * (-2.0 * w * s - w * w * t * c), path.rho_y * (2.0 * w * c - w * w * t * s), 0.0);
  return pt;
}

TrajectoryPoint SpiralPath::sample(double t) const noexcept {
  TrajectoryPoint pt = lindelta::sample(*this, std::clamp(t, 0.0, T));
  pt.t = t;
  return pt;
}

std::optional<SpiralPath> paper_trajectory(std::string_view name) noexcept {
  SpiralPath p;
  p.omega = 10.0;
  p.T = 2.0;
  if (name == "spiral") {  // paper eq. 53, Fig. 5, 8, 9
    p.id = "spiral";
    p.centre = Vec3(0, 0, -0.900);
    p.rho_x = p.rho_y = -0.040;
    p.v_z = -0.040;
  } else if (name == "load-x") {  // load test, Fig. 12a/13a
    p.id = "load-x";
    p.centre = Vec3(0, 0, -0.980);
    p.rho_x = -0.100;
    p.load = 0.1;
  } else if (name == "load-y") {  // load test, Fig. 12b/13b
    p.id = "load-y";
    p.centre = Vec3(0, 0, -0.980);
    p.rho_y = -0.100;
    p.load = 0.1;
  } else {
    return std::nullopt;
  }
  return p;
}

}  // namespace lindelta
