// Paths shared by the trajectory tests: the standard pick-and-place half
// (25 mm up, 305 mm across, 25 mm down, corners blended 12.5 mm) and a
// three-dimensional one.
#pragma once
#include <memory>

#include "lindelta/trajectory/path.hpp"

namespace lindelta::test {

inline std::shared_ptr<const BlendedPath> standard_half() {
  const double z = -0.98, h = 0.1525, lift = 0.025;
  return std::make_shared<const BlendedPath>(
      std::vector<Vec3>{{-h, 0, z}, {-h, 0, z + lift}, {h, 0, z + lift}, {h, 0, z}},
      std::vector<double>{0, 0.0125, 0.0125, 0});
}

inline std::shared_ptr<const BlendedPath> diagonal_3d() {
  return std::make_shared<const BlendedPath>(
      std::vector<Vec3>{{0.05, -0.12, -0.92}, {-0.10, 0.08, -0.98}, {0.12, 0.10, -1.02}, {0.0, 0.0, -0.95}},
      std::vector<double>{0, 0.04, 0.03, 0});
}

}  // namespace lindelta::test
