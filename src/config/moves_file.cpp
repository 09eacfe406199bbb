// The moves file: docs/motion.md describes every key; each is checked here.
#include "lindelta/config/moves_file.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include "read_text.hpp"
#include "yaml_reader.hpp"

namespace lindelta {

namespace {

using config_detail::fail_at;
using config_detail::Map;
using config_detail::non_negative;
using config_detail::num;
using config_detail::positive;
using config_detail::Range;

constexpr std::size_t kMaxMovesBytes = 16u << 20;
constexpr std::size_t kMaxMoves = 100000;

// A limit the file may lower but not raise.
std::optional<double> at_most(const Map& m, const char* key, double config_value, const char* config_key) {
  if (!m.has(key)) return std::nullopt;
  const double v = m.number(key, positive(1e6));
  if (v > config_value)
    m.fail(key, "must be <= the config's " + std::string(config_key) + " " + num(config_value) + " (got " + num(v) + ")");
  return v;
}

MovesFile parse(const YAML::Node& root, const std::string& file, const ControllerConfig& cfg) {
  MovesFile mf;
  mf.path = file;
  if (root.IsNull() || !root.IsDefined()) fail_at(file, root.Mark(), "", "empty: expected at least the key moves");
  const Map top(file, root, "", {"payload", "profile", "limits", "start", "moves"});
  if (top.has("payload")) mf.payload = top.number("payload", non_negative(1e3));
  if (top.has("profile")) {
    const std::string p = top.string("profile");
    if (p == "time-optimal")
      mf.profile = Profile::TimeOptimal;
    else if (p == "jerk-limited")
      mf.profile = Profile::JerkLimited;
    else
      top.fail("profile", "must be time-optimal or jerk-limited (got '" + p + "')");
  }
  if (top.has("limits")) {
    const Map l = top.map("limits", {"torque", "velocity", "acceleration", "jerk"});
    const Vec3 tau = torque_limit(cfg);
    mf.torque = at_most(l, "torque", tau.maxCoeff(), "torque limit");
    mf.velocity = at_most(l, "velocity", cfg.limits.max_velocity, "limits.velocity");
    mf.acceleration = at_most(l, "acceleration", cfg.limits.max_acceleration, "limits.acceleration");
    if (l.has("jerk")) mf.jerk = l.number("jerk", positive(1e7));
  }
  const Range coord{-10, 10};
  if (top.has("start")) mf.start = top.vec3("start", coord);
  const std::vector<Map> moves = top.maps("moves", 1, kMaxMoves, {"to", "blend", "dwell"});
  for (const Map& m : moves) {
    Move mv;
    const std::vector<double> to = m.numbers("to", 3, coord);
    mv.to = Vec3(to[0], to[1], to[2]);
    mv.blend = m.number_or("blend", non_negative(1.0), 0.0);
    mv.dwell = m.number_or("dwell", non_negative(3600), 0.0);
    mv.line = m.line("to");
    mf.moves.push_back(mv);
  }
  return mf;
}

}  // namespace

MovesFile parse_moves(std::string_view yaml_text, const std::string& path, const ControllerConfig& cfg) {
  if (yaml_text.find('\0') != std::string_view::npos)
    throw ConfigError(path, 0, "", "contains a NUL byte: not a YAML text file");
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::DeepRecursion&) {
    throw ConfigError(path, 0, "YAML", "nested too deeply (yaml-cpp's recursion limit)");
  } catch (const YAML::Exception& e) {
    fail_at(path, e.mark, "YAML", "malformed: " + e.msg);
  }
  try {
    return parse(root, path, cfg);
  } catch (const YAML::Exception& e) {
    fail_at(path, e.mark, "YAML", e.msg);
  }
}

MovesFile load_moves(const std::string& path, const ControllerConfig& cfg) {
  return parse_moves(config_detail::read_text(path, kMaxMovesBytes), path, cfg);
}

MovePlanOptions plan_options(const MovesFile& f, const ControllerConfig& cfg) {
  MovePlanOptions o;
  o.profile = f.profile;
  o.limits.max_torque = torque_limit(cfg);
  if (f.torque) o.limits.max_torque = o.limits.max_torque.cwiseMin(*f.torque);
  o.limits.max_velocity = f.velocity.value_or(cfg.limits.max_velocity);
  o.limits.max_acceleration = f.acceleration.value_or(cfg.limits.max_acceleration);
  if (f.jerk) o.jerk = *f.jerk;
  o.check_rate = cfg.cycle_rate;
  return o;
}

}  // namespace lindelta
