// The config sections lindelta_ctrl serve reads: manual: (the jog) and
// serve: (ramps, queue, record), each key optional, each refused on its line.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "lindelta/config/load.hpp"

namespace {

using namespace lindelta;

const std::string kYaml = LINDELTA_SOURCE_DIR "/config/lindelta.yaml";

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(CellConfig, DefaultsWithoutTheSections) {
  const lindelta::Setup s = load_setup(kYaml);
  EXPECT_EQ(s.config.manual.max_speed, 0.25);
  EXPECT_EQ(s.config.manual.deadman, 0.2);
  EXPECT_EQ(s.config.serve.override_ramp, 0.5);
  EXPECT_EQ(s.config.serve.queue, 64);
  EXPECT_EQ(s.config.serve.record_files, 16);
}

TEST(CellConfig, SectionsRead) {
  const std::string y = slurp(kYaml) +
                        "\nmanual: {max_speed: 0.1, deadman: 0.5, acceleration: 2, jerk: 20}\n"
                        "serve: {override_ramp: 0.2, stop_ramp: 0.1, queue: 8, max_connections: 4,\n"
                        "        read_only_without_token: true, record_file_mb: 2, record_files: 3}\n";
  const lindelta::Setup s = parse_setup(y, kYaml);
  EXPECT_EQ(s.config.manual.max_speed, 0.1);
  EXPECT_EQ(s.config.manual.deadman, 0.5);
  EXPECT_EQ(s.config.manual.acceleration, 2.0);
  EXPECT_EQ(s.config.manual.jerk, 20.0);
  EXPECT_EQ(s.config.serve.override_ramp, 0.2);
  EXPECT_EQ(s.config.serve.stop_ramp, 0.1);
  EXPECT_EQ(s.config.serve.queue, 8);
  EXPECT_EQ(s.config.serve.max_connections, 4);
  EXPECT_TRUE(s.config.serve.read_only_without_token);
  EXPECT_EQ(s.config.serve.record_file_mb, 2.0);
  EXPECT_EQ(s.config.serve.record_files, 3);
}

// A bad value or an unknown key: one error naming the file, the line and the key.
TEST(CellConfig, RefusedOnItsLine) {
  const std::string base = slurp(kYaml);
  int lines = 0;
  for (char ch : base) lines += ch == '\n';
  const std::string line = std::to_string(lines + 2);  // the appended section's line
  struct Case {
    std::string yaml, key;
  } cases[] = {{"manual: {deadman: 0}", "manual.deadman"},
               {"manual: {max_speed: -1}", "manual.max_speed"},
               {"serve: {record_files: 1}", "serve.record_files"},
               {"serve: {queue: 1.5}", "serve.queue"},
               {"serve: {overide_ramp: 0.2}", "overide_ramp"}};
  for (const Case& c : cases) {
    try {
      parse_setup(base + "\n" + c.yaml + "\n", kYaml);
      ADD_FAILURE() << "accepted " << c.yaml;
    } catch (const ConfigError& e) {
      const std::string w = e.what();
      EXPECT_NE(w.find("lindelta.yaml:" + line), std::string::npos) << c.yaml << ": " << w;
      EXPECT_NE(w.find(c.key), std::string::npos) << c.yaml << ": " << w;
    }
  }
}

}  // namespace
