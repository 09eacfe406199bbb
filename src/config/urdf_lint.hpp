// The URDF as TinyXML sees it, before urdfdom: syntax errors with their line,
// the line of every <link> and <joint>, and numbers as written (urdfdom reads
// some malformed ones as 0 without a word).
#pragma once
#include <map>
#include <string>
#include <string_view>

namespace lindelta::config_detail {

struct UrdfLines {
  std::map<std::string, int> link, joint;  // name → 1-based line of its element
  int robot = 0;                           // line of <robot>
};

// ConfigError on: a NUL byte, nesting deeper than 256 elements (TinyXML
// recurses), malformed XML, no <robot>, a numeric attribute of <origin>,
// <axis>, <mass>, <inertia>, <limit>, <dynamics> that is not the right count
// of finite numbers, an <inertial> without <mass> or <inertia>.
UrdfLines lint_urdf(std::string_view text, const std::string& path);

}  // namespace lindelta::config_detail
