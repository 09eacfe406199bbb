// Shared test helpers: the paper's paths with the payload they carry.
#pragma once
#include <array>
#include <string_view>

#include "lindelta/model/robot.hpp"
#include "lindelta/trajectory/paper_trajectory.hpp"

namespace lindelta::test {

inline constexpr std::array<std::string_view, 3> kPaths{"spiral", "load-x", "load-y"};

inline Robot robot_for(const SpiralPath& path) {
  Robot robot = reference_robot();
  robot.m_load = *path.payload();
  return robot;
}

}  // namespace lindelta::test
