// The moves file: read with the config's strictness, every error one line
// "file:line: key: what", limits never above the config's.
#include <gtest/gtest.h>

#include "lindelta/config/load.hpp"
#include "lindelta/config/moves_file.hpp"

using namespace lindelta;

namespace {

ControllerConfig shipped() { return load_setup(std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml").config; }

TEST(MovesFile, TheShippedExampleReadsWithEveryKey) {
  const ControllerConfig cfg = shipped();
  const MovesFile f = load_moves(std::string(LINDELTA_SOURCE_DIR) + "/examples/moves/tray.yaml", cfg);
  EXPECT_EQ(*f.payload, 0.1);
  EXPECT_EQ(f.profile, Profile::TimeOptimal);
  ASSERT_TRUE(f.start);
  EXPECT_EQ(*f.start, Vec3(-0.15, 0, -0.98));
  ASSERT_EQ(f.moves.size(), 18u);
  EXPECT_EQ(f.moves[0].to, Vec3(-0.15, 0, -0.955));
  EXPECT_EQ(f.moves[0].blend, 0.0125);
  EXPECT_EQ(f.moves[2].dwell, 0.05);
  EXPECT_EQ(f.moves[0].line, 11);
  EXPECT_EQ(f.moves.back().line, 28);
  const MovePlanOptions o = plan_options(f, cfg);
  EXPECT_EQ(o.limits.max_acceleration, 25.0);
  EXPECT_EQ(o.limits.max_velocity, cfg.limits.max_velocity);
  EXPECT_EQ(o.limits.max_torque, torque_limit(cfg));
  // And it plans.
  Robot robot = reference_robot();
  const MovePlan plan = plan_moves(robot, *f.start, f.moves, o, f.payload);
  EXPECT_GT(plan.duration(), 1.0);
}

struct Bad {
  const char* text;
  int line;
  const char* where;
  const char* what;
};

void PrintTo(const Bad& b, std::ostream* os) { *os << b.where << ": " << b.what; }

class BadMoves : public ::testing::TestWithParam<Bad> {};

TEST_P(BadMoves, OneLineNamingFileLineAndKey) {
  const Bad& c = GetParam();
  try {
    parse_moves(c.text, "jobs/m.yaml", shipped());
    FAIL() << "accepted: " << c.text;
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.file(), "jobs/m.yaml");
    EXPECT_EQ(e.line(), c.line) << msg;
    EXPECT_EQ(e.where(), c.where) << msg;
    EXPECT_NE(msg.find(c.what), std::string::npos) << msg;
    EXPECT_EQ(msg.rfind("jobs/m.yaml:" + std::to_string(c.line) + ": ", 0), 0u) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadMoves,
    ::testing::Values(
        Bad{"moves:\n  - to: [0, 0, -0.9]\n    blnd: 0.01\n", 3, "moves[0].blnd", "unknown key"},
        Bad{"payload: 0.1\nspeed: 3\nmoves:\n  - to: [0, 0, -0.9]\n", 2, "speed", "unknown key"},
        Bad{"moves:\n  - to: [0, 0]\n", 2, "moves[0].to", "must be a list of 3 numbers"},
        Bad{"moves:\n  - to: [0, 0, -0.9]\n  - to: [0, x, -0.9]\n", 3, "moves[1].to[1]", "number"},
        Bad{"moves:\n  - to: [0, 0, -0.9]\n    blend: -0.01\n", 3, "moves[0].blend", "must be in [0, 1]"},
        Bad{"moves: []\n", 1, "moves", "must be a list of 1 to"},
        Bad{"profile: fastest\nmoves:\n  - to: [0, 0, -0.9]\n", 1, "profile", "time-optimal or jerk-limited"},
        Bad{"limits:\n  torque: 2.5\nmoves:\n  - to: [0, 0, -0.9]\n", 2, "limits.torque", "must be <= the config's"},
        Bad{"limits:\n  velocity: 1.5\nmoves:\n  - to: [0, 0, -0.9]\n", 2, "limits.velocity", "limits.velocity 1"},
        Bad{"payload: -1\nmoves:\n  - to: [0, 0, -0.9]\n", 1, "payload", "must be in [0, 1000]"},
        Bad{"moves:\n  - to: [0, 0, -0.9]\n    dwell: .nan\n", 3, "moves[0].dwell", "finite"},
        Bad{"start: [0, 0]\nmoves:\n  - to: [0, 0, -0.9]\n", 1, "start", "list of 3 numbers"},
        Bad{"moves:\n  - to: [0, 0, -0.9]\n  - [1, 2, 3]\n", 3, "moves[1]", "mapping"}));

TEST(MovesFile, EmptyAndMissingFilesAreErrorsToo) {
  EXPECT_THROW(parse_moves("", "e.yaml", shipped()), ConfigError);
  EXPECT_THROW(load_moves("/nonexistent/moves.yaml", shipped()), ConfigError);
}

}  // namespace
