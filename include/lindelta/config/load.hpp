// Loading the robot (URDF) and the controller configuration (YAML) from files.
// Set-up path: allocates, and throws ConfigError on any bad input, never crashes.
// The formats are documented where a user edits them: the naming contract in
// the comment of config/lindelta.urdf, every YAML key in config/lindelta.yaml.
// Unknown YAML keys are errors; so is URDF mass the model cannot carry.
#pragma once
#include <string>
#include <string_view>

#include "lindelta/config/error.hpp"
#include "lindelta/config/controller_config.hpp"
#include "lindelta/model/robot.hpp"

namespace lindelta {

// The config file a program uses unless told otherwise (relative to the working
// directory); its `robot.urdf` path is relative to the YAML file's folder.
inline constexpr const char* default_config_path = "config/lindelta.yaml";

struct Setup {
  Robot robot;              // geometry and masses from the URDF, drives etc. from the YAML
  ControllerConfig config;  // everything else
};

// Reads the YAML and the URDF it names. The Robot gets its chains and m_p from
// the URDF and its drives, payload and singularity margins from the YAML.
Setup load_setup(const std::string& yaml_path);
// The same from text already in memory; `yaml_path` names it in messages and
// anchors the relative URDF path.
Setup parse_setup(std::string_view yaml_text, const std::string& yaml_path);

// The geometry and masses only (chains, m_p, name); drives, payload and
// singularity limits keep their defaults (drive r = J_m = 0: not yet usable).
Robot load_urdf(const std::string& path);
Robot parse_urdf(std::string_view xml_text, const std::string& path);

}  // namespace lindelta
