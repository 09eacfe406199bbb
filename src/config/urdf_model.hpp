// What the URDF loader knows beyond the Robot, for the YAML loader's cross-checks.
#pragma once
#include <array>
#include <string>
#include <string_view>

#include "lindelta/model/robot.hpp"

namespace lindelta::config_detail {

struct UrdfModel {
  Robot robot;                          // chains, m_p, name
  std::array<double, 3> rail_velocity;  // <limit velocity> of rail_1..3 [m/s]
  std::array<int, 3> rail_line;         // line of each rail's <joint>, 0 if unknown
};

UrdfModel read_urdf(std::string_view xml_text, const std::string& path);
UrdfModel read_urdf_file(const std::string& path);

}  // namespace lindelta::config_detail
