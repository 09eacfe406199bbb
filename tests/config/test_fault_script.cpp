// The fault script of lindelta_simdrives --faults: what it holds reaches the
// schedule; every mistake is "file:line: key: what".
#include <gtest/gtest.h>

#include <string>

#include "lindelta/config/fault_script_file.hpp"

using namespace lindelta;
using sim::ScriptedFaultKind;

TEST(FaultScript, EveryFaultAndItsFields) {
  const auto f = parse_fault_script(
      "faults:\n"
      "  - {at: 2.0, node: 2, fault: emcy, code: 0x2310}\n"
      "  - {cycle: 1500, node: 1, fault: following_error, for: 0.5}\n"
      "  - {at: 3, node: 3, fault: heartbeat_stop}\n"
      "  - {at: 4.0, node: 1, fault: emcy, code: 0x4310, persistent: true, for: 1.0}\n"
      "  - {at: 5, node: 2, fault: warning, code: 0xFF01}\n"
      "  - {at: 6, node: 2, fault: silence, for: 0.25}\n"
      "  - {at: 7, node: 2, fault: short_tpdo}\n"
      "  - {at: 8, node: 2, fault: power_stage_loss, for: 2}\n"
      "  - {at: 9, node: 3, fault: reboot}\n",
      "f.yaml");
  ASSERT_EQ(f.size(), 9u);
  EXPECT_EQ(f[0].kind, ScriptedFaultKind::Emcy);
  EXPECT_EQ(f[0].code, 0x2310);
  EXPECT_EQ(f[0].at, 2.0);
  EXPECT_EQ(f[0].cycle, -1);
  EXPECT_EQ(f[0].node, 2);
  EXPECT_EQ(f[0].line, 2);
  EXPECT_EQ(f[1].kind, ScriptedFaultKind::FollowingError);
  EXPECT_EQ(f[1].cycle, 1500);
  EXPECT_LT(f[1].at, 0);
  EXPECT_EQ(f[1].duration, 0.5);
  EXPECT_EQ(f[2].kind, ScriptedFaultKind::HeartbeatStop);
  EXPECT_TRUE(f[3].persistent);
  EXPECT_EQ(f[3].duration, 1.0);
  EXPECT_EQ(f[4].kind, ScriptedFaultKind::Warning);
  EXPECT_EQ(f[4].code, 0xFF01);
  EXPECT_EQ(f[5].kind, ScriptedFaultKind::Silence);
  EXPECT_EQ(f[6].kind, ScriptedFaultKind::ShortTpdo);
  EXPECT_EQ(f[7].kind, ScriptedFaultKind::PowerStageLoss);
  EXPECT_EQ(f[8].kind, ScriptedFaultKind::Reboot);
  EXPECT_EQ(f[8].line, 10);
}

TEST(FaultScript, MistakesNameFileLineAndKey) {
  const struct {
    const char* text;
    const char* message;
  } cases[] = {
      {"", "f.yaml: empty: expected the key faults"},
      {"fault: []\n", "f.yaml:1: fault: unknown key 'fault' (did you mean 'faults'?)"},
      {"faults: []\n", "f.yaml:1: faults: must be a list of 1 to 10000 entries (got 0)"},
      {"faults:\n  - {at: 1, node: 2, fault: emcy}\n", "f.yaml:2: faults[0].code: missing (required)"},
      {"faults:\n  - {at: 1, node: 2, fault: explode}\n", "f.yaml:2: faults[0].fault: unknown fault 'explode'"},
      {"faults:\n  - {node: 2, fault: silence}\n",
       "f.yaml:2: faults[0].fault: needs exactly one of at: (seconds) or cycle: (SYNC count)"},
      {"faults:\n  - {at: 1, cycle: 3, node: 2, fault: silence}\n", "needs exactly one of at:"},
      {"faults:\n  - {at: 1, node: 0, fault: silence}\n", "f.yaml:2: faults[0].node: must be in [1, 127] (got 0)"},
      {"faults:\n  - {at: -1, node: 2, fault: silence}\n", "f.yaml:2: faults[0].at:"},
      {"faults:\n  - {at: 1, node: 2, fault: reboot, for: 1}\n", "f.yaml:2: faults[0].for: cannot be undone: reboot"},
      {"faults:\n  - {at: 1, node: 2, fault: emcy, code: 0x2310, for: 1}\n",
       "faults[0].for: cannot be undone: emcy (without persistent: true a reset clears it)"},
      {"faults:\n  - {at: 1, node: 2, fault: silence, code: 5}\n", "faults[0].code: only for emcy and warning"},
      {"faults:\n  - {at: 1, node: 2, fault: silence, persistent: true}\n", "faults[0].persistent: only for emcy"},
      {"faults:\n  - {at: 1, node: 2, fault: emcy, code: 0x12345}\n", "faults[0].code: must be in [1, 65535]"},
      {"faults:\n  - {at: 1, node: 2, fault: silence, when: 3}\n", "f.yaml:2: faults[0].when: unknown key 'when'"},
      {"faults: [\n", "f.yaml:2: YAML: malformed"},
  };
  for (const auto& c : cases) {
    try {
      parse_fault_script(c.text, "f.yaml");
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(load_fault_script("/nonexistent/faults.yaml"), ConfigError);
  const int nodes[] = {1, 2, 3};
  try {
    parse_fault_script("faults:\n  - {at: 1, node: 2, fault: silence}\n  - {at: 1, node: 4, fault: silence}\n", "f.yaml",
                       nodes);
    ADD_FAILURE() << "node 4 accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "f.yaml:3: faults[1].node: 4 is none of the simulated drives (1, 2, 3)");
  }
}
