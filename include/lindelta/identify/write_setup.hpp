// Writes an identified setup: a copy of a model's YAML and URDF with a
// robot's dynamic parameters in them, usable as --config. The URDF gets the
// platform, slider and link masses (each <inertia> scaled with its mass); the
// YAML the URDF's new name, the payload, each axis' rotor inertia (split in the
// model's rotor : coupling : pulley proportions) and friction; every other key
// is kept (relative paths rebased to the new folder; comments are not kept).
// The result is read back with load_setup and must give the robot's
// parameters. Set-up code: allocates, throws IdentifyError, ConfigError or
// io::WriteError (naming the file and the system's reason).
#pragma once
#include <string>
#include <vector>

#include "lindelta/io/staged_files.hpp"
#include "lindelta/model/robot.hpp"

namespace lindelta::identify {

struct WrittenSetup {
  std::string yaml, urdf;             // the files written
  std::vector<std::string> changes;   // "m_s1 (slider_1 mass): 0.8 → 0.912 kg (+14.0 %)", …
  Robot robot;                        // the setup as read back
};

// The same into `files` (as OUT.yaml.tmp and OUT.urdf.tmp, read back from
// there): nothing has its final name until files.commit(), and nothing is
// left if it is never called. A missing folder of `out_yaml` is created.
WrittenSetup stage_setup(const std::string& model_yaml, const Robot& robot, const std::string& out_yaml,
                         io::StagedFiles& files, const std::string& header = "");

// `out_yaml`'s URDF is written beside it with the same stem and ".urdf".
// `header` (lines without '#') goes at the top of the YAML as a comment.
WrittenSetup write_setup(const std::string& model_yaml, const Robot& robot, const std::string& out_yaml,
                         const std::string& header = "");

}  // namespace lindelta::identify
