#include "homing_reader.hpp"

#include <cmath>
#include <string>

#include "read_text.hpp"

namespace lindelta::config_detail {

namespace {

// One integer for all three axes, or a list of three.
std::array<int, 3> methods_of(const Map& m, const char* key) {
  std::array<int, 3> out{};
  if (!m.is_list(key)) {
    out.fill(static_cast<int>(m.integer(key, -128, 127)));
  } else {
    const std::vector<double> v = m.numbers(key, 3, Range{-128, 127});
    for (std::size_t i = 0; i < 3; ++i) {
      if (v[i] != std::floor(v[i])) m.fail(key, "must be whole numbers (got " + num(v[i]) + ")");
      out[i] = static_cast<int>(v[i]);
    }
  }
  for (const int k : out)
    if (!canopen::known_homing_method(k))
      m.fail(key, "method " + std::to_string(k) + " is none lindelta knows: 17, 18 (limit switch), 19-22 (home switch), "
                  "33, 34 (index pulse), 35, 37 (current position), -1, -2 (hard stop and index)");
  return out;
}

void read_order(const Map& h, controller::LifecycleConfig& lc) {
  if (!h.is_list("order")) {
    const std::string o = h.string("order");
    if (o != "together")
      h.fail("order", "must be together (the three at once) or a list of the rails in turn, e.g. [1, 2, 3] (got '" + o + "')");
    lc.home_together = true;
    return;
  }
  const std::vector<double> v = h.numbers("order", 3, Range{1, 3});
  std::array<bool, 3> used{};
  for (std::size_t i = 0; i < 3; ++i) {
    const int r = static_cast<int>(v[i]);
    if (v[i] != r || used[static_cast<std::size_t>(r - 1)]) h.fail("order", "must name rails 1, 2 and 3 once each");
    used[static_cast<std::size_t>(r - 1)] = true;
    lc.home_order[i] = r - 1;
  }
  lc.home_together = false;
}

sim::RailConfig read_rail(const Map& m) {
  sim::RailConfig r;
  r.home_switch = m.number_or("home_switch", any_finite(), r.home_switch);
  if (m.has("limit_switches")) {
    const std::vector<double> v = m.numbers("limit_switches", 2, any_finite());
    if (!(v[0] < v[1])) m.fail("limit_switches", "needs [lower, upper] with lower < upper");
    r.limit_switches = {v[0], v[1]};
  }
  if (m.has("hard_stops")) {
    const std::vector<double> v = m.numbers("hard_stops", 2, any_finite());
    if (!(v[0] < v[1])) m.fail("hard_stops", "needs [lower, upper] with lower < upper");
    r.hard_stops = {v[0], v[1]};
  }
  r.index = m.number_or("index", any_finite(), r.index);
  r.bounce = m.number_or("bounce", non_negative(0.1), r.bounce);
  return r;
}

}  // namespace

void read_encoder(const Map& a, canopen::AxisConfig& out) {
  if (!a.has("encoder")) return;
  const std::string e = a.string("encoder");
  if (e == "absolute") out.encoder = canopen::EncoderKind::Absolute;
  else if (e == "incremental") out.encoder = canopen::EncoderKind::Incremental;
  else a.fail("encoder", "must be absolute (count 0 is home_offset) or incremental (homing before any motion), got '" + e + "'");
}

void read_homing(const Map& top, ControllerConfig& cfg, HomingKeys& keys) {
  const Map h = top.map("homing", {"method", "search_speed", "zero_speed", "acceleration", "offset", "timeout", "order",
                                   "jump_speed"});
  canopen::HomingConfig& c = cfg.homing;
  if (h.has("method")) {
    keys.method = true;
    keys.methods = methods_of(h, "method");
  }
  if (h.has("offset")) {
    keys.offset = true;
    keys.offsets = h.vec3("offset", Range{-100, 100});
  }
  c.search_speed = h.number_or("search_speed", positive(10), c.search_speed);
  c.zero_speed = h.number_or("zero_speed", positive(10), c.zero_speed);
  c.acceleration = h.number_or("acceleration", positive(1e3), c.acceleration);
  c.timeout = h.number_or("timeout", positive(3600), c.timeout);
  if (h.has("jump_speed")) {
    keys.jump_speed = true;
    c.jump_speed = h.number("jump_speed", non_negative(1e3));
  }
  if (h.has("order")) read_order(h, cfg.lifecycle);
}

void read_nmt_reset(const Map& b, canopen::BusConfig& out) {
  if (!b.has("nmt_reset")) return;
  const std::string r = b.string("nmt_reset");
  if (r == "communication") out.reset = canopen::NmtReset::Communication;
  else if (r == "node") out.reset = canopen::NmtReset::Node;
  else b.fail("nmt_reset", "must be communication (drives keep their homing) or node (many restart and lose it), got '" + r + "'");
}

void read_sim_start_and_rails(const Map& s, sim::PlantConfig& out) {
  if (s.has("start_position")) {
    if (s.is_list("start_position")) {
      const std::vector<double> v = s.numbers("start_position", 3, any_finite());
      out.start_position = Vec3(v[0], v[1], v[2]);
    } else if (s.string("start_position") == "random") {
      out.random_start = true;
    } else {
      s.fail("start_position", "must be [d1, d2, d3] (the true slider positions at power-up, m) or random (got '" +
                                   s.string("start_position") + "')");
    }
  }
  if (!s.has("rails")) return;
  static constexpr std::initializer_list<const char*> keys{"home_switch", "limit_switches", "hard_stops", "index", "bounce"};
  if (s.is_list("rails")) {
    const std::vector<Map> rails = s.maps("rails", 3, keys);
    for (std::size_t i = 0; i < 3; ++i) out.rails[i] = read_rail(rails[i]);
  } else {
    out.rails.fill(read_rail(s.map("rails", keys)));
  }
}

void finish_homing(const Robot& robot, const HomingKeys& keys, ControllerConfig& cfg) {
  for (std::size_t i = 0; i < 3; ++i) {
    canopen::AxisConfig& ax = cfg.axis[i];
    const Chain& ch = robot.chain[i];
    const bool top_low = ch.s.z() < 0;  // the top of the rail is its end with the higher z
    // A home switch on between its edge and the top: a negative home switch if the top is at negative counts.
    const bool top_negative = top_low == (ax.polarity > 0);
    ax.homing_method = static_cast<std::int8_t>(keys.method ? keys.methods[i] : top_negative ? 21 : 19);
    const double home = top_low ? ch.d_min + 0.02 : ch.d_max - 0.02;
    ax.homing_offset = keys.offset ? keys.offsets[static_cast<Eigen::Index>(i)] : home - ax.home_offset;
  }
  if (!keys.jump_speed) cfg.homing.jump_speed = 4 * cfg.limits.max_velocity;
}

}  // namespace lindelta::config_detail
