// axes[].encoder, the optional homing: section, bus.nmt_reset and the
// simulated rails (sim.start_position, sim.rails): what they mean once read,
// the defaults (a home switch near the top of each rail), and one file:line
// error for each bad value.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "lindelta/config/controller_config.hpp"
#include "lindelta/config/error.hpp"
#include "lindelta/config/load.hpp"
#include "shipped_yaml.hpp"

using namespace lindelta;

namespace {

const std::string& kYaml = test::kShippedYaml;
using test::shipped;

// The shipped file with `extra` appended (a top-level section) and every
// axis's home_offset line followed by `axis_line` (if any).
std::string with(const std::string& extra, const std::string& axis_line = "") {
  std::string y = shipped();
  if (!axis_line.empty()) {
    const std::string key = "    home_offset: 0.30";
    for (std::size_t at = y.find(key); at != std::string::npos; at = y.find(key, at + 1)) {
      const std::size_t eol = y.find('\n', at);
      y.insert(eol + 1, "    " + axis_line + "\n");
    }
  }
  return y + "\n" + extra;
}

// The shipped file with `keys` (indented two spaces) first in its sim: section.
std::string with_sim(const std::string& keys) {
  std::string y = shipped();
  const std::size_t at = y.find("\nsim:\n");
  EXPECT_NE(at, std::string::npos);
  y.insert(at + 6, keys);
  return y;
}

// The line of the last occurrence (the text a case added is the last of its kind).
int line_of(const std::string& text, const std::string& needle) {
  std::size_t at = text.rfind(needle);
  if (needle.rfind("encoder", 0) == 0) at = text.find(needle);  // the first axis's
  EXPECT_NE(at, std::string::npos) << needle;
  int line = 1;
  for (std::size_t i = 0; i < at && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

std::string error_of(const std::string& text) {
  try {
    parse_setup(text, kYaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return "";
}

}  // namespace

TEST(HomingConfig, DefaultsAreAbsoluteEncodersAndAHomeSwitchNearTheTop) {
  const lindelta::Setup s = parse_setup(shipped(), kYaml);
  const ControllerConfig& c = s.config;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(c.axis[i].encoder, canopen::EncoderKind::Absolute);
    const int m = c.axis[i].homing_method;
    EXPECT_TRUE(m >= 19 && m <= 22) << "a home switch method, never 35/37, got " << m;
    const Chain& ch = s.robot.chain[i];
    const bool top_low = ch.s.z() < 0;
    const double home = c.axis[i].home_offset + c.axis[i].homing_offset;
    EXPECT_NEAR(home, top_low ? ch.d_min + 0.02 : ch.d_max - 0.02, 1e-12) << "axis " << i;
  }
  EXPECT_EQ(c.bus.reset, canopen::NmtReset::Communication);
  EXPECT_TRUE(c.lifecycle.home_together);
  EXPECT_NEAR(c.homing.jump_speed, 4 * c.limits.max_velocity, 1e-12);
  const canopen::MasterConfig m = master_config(c);
  EXPECT_EQ(m.homing.timeout, c.homing.timeout);
  EXPECT_EQ(m.axes[0].homing_method, c.axis[0].homing_method);
}

TEST(HomingConfig, TheSectionReachesTheMasterAndTheLifecycle) {
  const std::string y = with(
      "homing:\n  method: [17, 18, 33]\n  search_speed: 0.04\n  zero_speed: 0.004\n  acceleration: 0.3\n"
      "  offset: [0.001, -0.002, 0.003]\n  timeout: 12\n  order: [2, 3, 1]\n",
      "encoder: incremental");
  const std::string y2 = y.substr(0, y.find("bus:\n")) + "bus:\n  nmt_reset: node\n" + y.substr(y.find("bus:\n") + 5);
  const lindelta::Setup s = parse_setup(y2, kYaml);
  const ControllerConfig& c = s.config;
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(c.axis[i].encoder, canopen::EncoderKind::Incremental);
  EXPECT_EQ(c.axis[0].homing_method, 17);
  EXPECT_EQ(c.axis[1].homing_method, 18);
  EXPECT_EQ(c.axis[2].homing_method, 33);
  EXPECT_DOUBLE_EQ(c.axis[1].homing_offset, -0.002);
  EXPECT_DOUBLE_EQ(c.homing.search_speed, 0.04);
  EXPECT_DOUBLE_EQ(c.homing.zero_speed, 0.004);
  EXPECT_DOUBLE_EQ(c.homing.acceleration, 0.3);
  EXPECT_DOUBLE_EQ(c.homing.timeout, 12);
  EXPECT_FALSE(c.lifecycle.home_together);
  EXPECT_EQ(c.lifecycle.home_order, (std::array<int, 3>{1, 2, 0}));
  EXPECT_EQ(c.bus.reset, canopen::NmtReset::Node);
}

TEST(HomingConfig, SimulatedRailsAndStartPosition) {
  const lindelta::Setup s = parse_setup(
      with_sim("  start_position: [0.35, 0.36, 0.37]\n  rails: {home_switch: 0.31, bounce: 0.0005}\n"), kYaml);
  ASSERT_TRUE(s.config.sim.start_position);
  EXPECT_DOUBLE_EQ((*s.config.sim.start_position)[1], 0.36);
  for (const auto& r : s.config.sim.rails) {
    EXPECT_DOUBLE_EQ(r.home_switch, 0.31);
    EXPECT_DOUBLE_EQ(r.bounce, 0.0005);
  }
}

// Each bad value: one error naming the file, the line and the key.
TEST(HomingConfig, BadValuesNameFileLineAndKey) {
  struct Case {
    std::string text, at, expect;
  };
  const Case cases[] = {
      {with("", "encoder: optical"), "encoder: optical", "axes[0].encoder: must be absolute"},
      {with("homing:\n  method: 35.5\n"), "method: 35.5", "homing.method"},
      {with("homing:\n  method: 36\n"), "method: 36", "method 36 is none lindelta knows"},
      {with("homing:\n  method: [17, 18]\n"), "method: [17, 18]", "homing.method"},
      {with("homing:\n  search_speed: -1\n"), "search_speed: -1", "homing.search_speed"},
      {with("homing:\n  timeout: 0\n"), "timeout: 0", "homing.timeout"},
      {with("homing:\n  order: sideways\n"), "order: sideways", "must be together"},
      {with("homing:\n  order: [1, 1, 2]\n"), "order: [1, 1, 2]", "rails 1, 2 and 3 once each"},
      {with("homing:\n  speed: 1\n"), "speed: 1", "homing.speed"},
      {with_sim("  start_position: here\n"), "start_position: here", "sim.start_position"},
      {with_sim("  rails: {limit_switches: [0.5, 0.2]}\n"), "rails:", "lower < upper"},
  };
  for (const Case& c : cases) {
    const std::string w = error_of(c.text);
    const std::string where = "lindelta.yaml:" + std::to_string(line_of(c.text, c.at)) + ":";
    EXPECT_NE(w.find(where), std::string::npos) << "want " << where << " in: " << w;
    EXPECT_NE(w.find(c.expect), std::string::npos) << "want '" << c.expect << "' in: " << w;
    EXPECT_EQ(w.find('\n'), std::string::npos) << "one line: " << w;
  }
}
