// The user's moves file (lindelta_ctrl plan/run --moves FILE.yaml), read with
// the config's strictness: an unknown key, a value of the wrong kind or out of
// range, or a limit above the config's is an error "file:line: key: what".
// The format, with every key, is in docs/motion.md:
//
//   payload: 0.1                 # [kg] optional; default robot.payload
//   profile: time-optimal        # or jerk-limited; optional
//   limits: {torque: 1.5, velocity: 0.8, acceleration: 20, jerk: 2000}  # optional, each
//   start: [0, 0, -0.95]         # optional: where `plan` begins (run: the robot's pose)
//   moves:
//     - to: [0.1, 0, -0.95]      # [m] platform centre
//       blend: 0.01              # [m] corner radius into the next move (0: stop here)
//     - {to: [0.1, 0.1, -0.95], dwell: 0.5}   # [s] wait there
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lindelta/config/controller_config.hpp"
#include "lindelta/config/error.hpp"
#include "lindelta/trajectory/moves.hpp"

namespace lindelta {

struct MovesFile {
  std::string path;
  std::optional<Vec3> start;
  std::optional<double> payload;  // [kg]
  Profile profile = Profile::TimeOptimal;
  // Tighter limits than the config's, where given.
  std::optional<double> torque, velocity, acceleration, jerk;
  std::vector<Move> moves;  // each with its line in the file
};

// Throws ConfigError. `config` bounds the limits the file may set.
MovesFile load_moves(const std::string& path, const ControllerConfig& config);
MovesFile parse_moves(std::string_view yaml_text, const std::string& path, const ControllerConfig& config);

// What to plan the file's moves with: the config's limits (torque per motor:
// torque_limit()), tightened by the file's, its profile and jerk.
MovePlanOptions plan_options(const MovesFile& file, const ControllerConfig& config);

}  // namespace lindelta
