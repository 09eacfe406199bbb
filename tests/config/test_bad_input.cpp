// Every kind of bad input the issue lists (and a few more) is rejected with
// one ConfigError naming the file, the line, the element or key and what is
// wrong; nothing reaches stderr. Fixtures: tests/config/bad/ (make_fixtures.py).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "lindelta/config/load.hpp"

using namespace lindelta;

namespace {

const std::string kBad = std::string(LINDELTA_SOURCE_DIR) + "/tests/config/bad/";

struct Case {
  const char* file;   // under tests/config/bad/
  const char* error_file;  // the file the message must name (a YAML may point at a URDF)
  int line;           // 0: no line (file-level problem)
  const char* where;  // the element or key, as the message names it
  std::vector<const char*> what;  // fragments of what is wrong
};

std::ostream& operator<<(std::ostream& os, const Case& c) { return os << c.file; }

const std::vector<Case> kCases = {
    // --- URDF ---
    {"no_such_file.urdf", "no_such_file.urdf", 0, "", {"cannot open the file", "No such file"}},
    {"malformed.urdf", "malformed.urdf", 107, "XML", {"malformed", "end tag"}},
    {"latin1.urdf", "latin1.urdf", 3, "XML", {"not UTF-8 text: byte 0xe9"}},
    {"cut_utf8.urdf", "cut_utf8.urdf", 214, "XML", {"not UTF-8 text: byte 0xd4"}},
    {"not_urdf.urdf", "not_urdf.urdf", 0, "XML", {"no <robot> root element"}},
    {"deep.urdf", "deep.urdf", 0, "XML", {"nested deeper than 256"}},
    {"missing_mass.urdf", "missing_mass.urdf", 101, "link 'slider_2'", {"missing mass", "<inertial>"}},
    {"missing_mass_element.urdf", "missing_mass_element.urdf", 80, "link 'link_1'", {"<inertial> has no <mass>"}},
    {"negative_mass.urdf", "negative_mass.urdf", 167, "link 'link_3'", {"mass must be > 0", "got -0.12"}},
    {"inertia_not_pd.urdf", "inertia_not_pd.urdf", 187, "link 'platform'", {"inertia is not positive definite", "eigenvalues -0.00944"}},
    {"nan.urdf", "nan.urdf", 52, "joint 'rail_1'", {"<origin xyz=", "'nan' is not a finite number"}},
    {"inf.urdf", "inf.urdf", 190, "link 'platform'", {"<mass value=\"inf\">", "'inf' is not a finite number"}},
    {"bad_vector.urdf", "bad_vector.urdf", 142, "joint 'rail_3'", {"<axis xyz=", "needs 3 numbers"}},
    {"zero_axis.urdf", "zero_axis.urdf", 94, "joint 'rail_2'", {"rail <axis> has zero length"}},
    {"missing_platform_frame.urdf", "missing_platform_frame.urdf", 187, "link 'platform_joint_3'", {"missing loop-closure frame", "link_3_tip"}},
    {"missing_tip_frame.urdf", "missing_tip_frame.urdf", 79, "link 'link_1_tip'", {"missing loop-closure frame", "fixed to 'link_1'"}},
    {"short_link.urdf", "short_link.urdf", 130, "link 'link_2_tip'", {"link lengths 0.6, 0.1, 0.6 m", "do not close the loops"}},
    {"link_com_off.urdf", "link_com_off.urdf", 79, "link 'link_1'", {"centre of mass at 0 0 -0.31", "mid-length of the 0.6 m"}},
    {"two_rails.urdf", "two_rails.urdf", 44, "joint 'rail_3'", {"three rails not found", "found: axis_3, rail_1, rail_2"}},
    {"rail_revolute.urdf", "rail_revolute.urdf", 49, "joint 'rail_1'", {"must be prismatic (is revolute)"}},
    {"unmodelled_mass.urdf", "unmodelled_mass.urdf", 205, "link 'platform_joint_2'", {"has a mass but is none of the model's bodies"}},
    {"dangling_joint.urdf", "dangling_joint.urdf", 94, "joint 'rail_2'", {"rejected by urdfdom", "[slider_9]", "not found"}},
    {"joint_loop.urdf", "joint_loop.urdf", 94, "joint 'rail_2'", {"the joints form a loop (link_2 -> slider_2_cross -> slider_2 -> link_2)"}},
    {"two_parents.urdf", "two_parents.urdf", 94, "joint 'rail_2'", {"link 'slider_2' is already the child of joint 'link_1_tip_joint'"}},
    {"no_limit.urdf", "no_limit.urdf", 94, "joint 'rail_2'", {"rejected by urdfdom", "without limits"}},
    // --- YAML ---
    {"no_such_file.yaml", "no_such_file.yaml", 0, "", {"cannot open the file", "No such file"}},
    {"empty.yaml", "empty.yaml", 0, "", {"empty"}},
    {"deep.yaml", "deep.yaml", 0, "YAML", {"nested too deeply"}},
    {"top_list.yaml", "top_list.yaml", 1, "(top level)", {"must be a mapping", "got a list"}},
    {"malformed.yaml", "malformed.yaml", 16, "YAML", {"malformed", "end of sequence flow not found"}},
    {"unknown_key.yaml", "unknown_key.yaml", 43, "axes[1].pulley_radious", {"unknown key 'pulley_radious'", "did you mean 'pulley_radius'?"}},
    {"unknown_top_key.yaml", "unknown_top_key.yaml", 61, "buss", {"unknown key 'buss'", "did you mean 'bus'?"}},
    {"duplicate_key.yaml", "duplicate_key.yaml", 16, "controller.mode", {"duplicate key", "first given on line 15"}},
    {"missing_key.yaml", "missing_key.yaml", 42, "axes[1].rated_torque", {"missing (required)"}},
    {"negative_pulley.yaml", "negative_pulley.yaml", 52, "axes[2].pulley_radius", {"must be in (0, 1]", "got -0.031"}},
    {"zero_counts.yaml", "zero_counts.yaml", 37, "axes[0].counts_per_rev", {"must be in [1, 4294967296]", "got 0"}},
    {"zero_cycle_rate.yaml", "zero_cycle_rate.yaml", 14, "controller.cycle_rate", {"must be in (0, 100000]", "got 0"}},
    {"nan.yaml", "nan.yaml", 8, "robot.payload", {"must be a finite number", "got .nan"}},
    {"inf.yaml", "inf.yaml", 64, "bus.sdo_timeout", {"must be a finite number", "got .inf"}},
    {"negative_payload.yaml", "negative_payload.yaml", 8, "robot.payload", {"must be in [0, 1000]", "got -0.1"}},
    {"not_a_number.yaml", "not_a_number.yaml", 26, "limits.approach_speed", {"must be a number", "got 'fast'"}},
    {"bad_mode.yaml", "bad_mode.yaml", 15, "controller.mode", {"must be csp", "got 'csv'"}},
    {"duplicate_node.yaml", "duplicate_node.yaml", 51, "axes[2].node_id", {"node id 1 is already used by axes[0]"}},
    {"two_axes.yaml", "two_axes.yaml", 33, "axes", {"must be a list of 3 entries", "got 2"}},
    {"zero_polarity.yaml", "zero_polarity.yaml", 47, "axes[1].polarity", {"must be 1 or -1"}},
    {"heartbeat.yaml", "heartbeat.yaml", 67, "bus.heartbeat_timeout", {"must exceed heartbeat_period 0.05 s"}},
    {"position_outside.yaml", "position_outside.yaml", 21, "limits.position", {"leaves the travel [0.3, 0.9] of rail_1"}},
    {"missing_urdf.yaml", "missing_urdf.yaml", 7, "robot.urdf", {"no such file", "no_such_robot.urdf", "relative to the folder"}},
    // A YAML naming a bad URDF: the message is about the URDF.
    {"bad_urdf.yaml", "zero_axis.urdf", 94, "joint 'rail_2'", {"rail <axis> has zero length"}},
};

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, RejectedWithOneClearMessage) {
  const Case& c = GetParam();
  const std::string path = kBad + c.file;
  const bool urdf = std::string(c.file).find(".urdf") != std::string::npos;
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  bool threw = false;
  try {
    if (urdf)
      (void)load_urdf(path);
    else
      (void)load_setup(path);
  } catch (const ConfigError& e) {
    threw = true;
    const std::string msg = e.what();
    EXPECT_EQ(e.file(), kBad + c.error_file) << msg;
    EXPECT_EQ(e.line(), c.line) << msg;
    EXPECT_EQ(e.where(), c.where) << msg;
    const std::string head =
        kBad + c.error_file + (c.line ? ":" + std::to_string(c.line) : std::string()) + ": ";
    EXPECT_EQ(msg.rfind(head, 0), 0u) << msg;
    if (*c.where) {
      EXPECT_NE(msg.find(std::string(c.where) + ": "), std::string::npos) << msg;
    }
    for (const char* w : c.what) EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
  }
  const std::string err = testing::internal::GetCapturedStderr();
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_TRUE(threw) << c.file << " was accepted";
  EXPECT_EQ(err, "") << "the loader wrote to stderr";
  EXPECT_EQ(out, "") << "the loader wrote to stdout";
}

INSTANTIATE_TEST_SUITE_P(Fixtures, BadInput, ::testing::ValuesIn(kCases),
                         [](const testing::TestParamInfo<Case>& info) {
                           std::string n = info.param.file;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

// The fixtures' common base is itself fine: each failure above is its one edit.
TEST(BadInput, BaseOfTheYamlFixturesLoads) {
  const lindelta::Setup s = load_setup(kBad + "good.yaml");
  EXPECT_EQ(s.config.axis[2].node_id, 3);
}

TEST(BadInput, DirectoryIsNotAFile) {
  try {
    (void)load_setup(kBad);
    FAIL() << "a directory was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
}

TEST(BadInput, NulBytesAreRejected) {
  const std::string text("robot:\0 x", 9);
  EXPECT_THROW(parse_setup(text, "nul.yaml"), ConfigError);
  EXPECT_THROW(parse_urdf(std::string("<robot name=\"x\">\0</robot>", 25), "nul.urdf"), ConfigError);
}

}  // namespace
