// Config combinations that make a confirmed stop impossible, and the turn-2
// remnants, through the real program: `plan` and `run --bus sim` both exit 3
// with one line "lindelta_ctrl: FILE:LINE: KEY: what", print nothing on
// stdout and write nothing (no --out file, no --out folder). The rules
// themselves are tested in tests/config/test_setup_rules.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "cli.hpp"

using namespace lindelta::test;
namespace fs = std::filesystem;

namespace {

const std::string kCtrl = LINDELTA_CTRL;

struct Case {
  const char* name;
  std::vector<std::pair<std::string, std::string>> edits;
  const char* anchor;  // text on the key's line of the edited file (the message's FILE:LINE)
  const char* key;
  const char* what;
};

const std::vector<Case> kCases = {
    // The turn-2 probe: 10 Hz (its heartbeat, following-error and settle times made to fit) with 20 standstill cycles = 2 s.
    {"standstill_window",
     {{"cycle_rate: 1000 ", "cycle_rate: 10 "}, {"    time: 0.01 ", "    time: 0.1 "},
      {"heartbeat_timeout: 0.15", "heartbeat_timeout: 0.2"}, {"settle_time: 0.01 ", "settle_time: 0.1 "}},
     "standstill_timeout:", "lifecycle.standstill_timeout", "a stop can never be confirmed in time"},
    {"heartbeat_10hz", {{"cycle_rate: 1000 ", "cycle_rate: 10 "}, {"heartbeat_timeout: 0.15", "heartbeat_timeout: 0.051"}},
     "heartbeat_timeout: 0.051", "bus.heartbeat_timeout", "cannot be kept at controller.cycle_rate 10 Hz"},
    {"following_error_time", {{"    time: 0.01 ", "    time: 0.0005 "}}, "    time: 0.0005 ", "controller.following_error.time",
     "shorter than 1 cycle"},
    {"one_count_per_rev", {{"counts_per_rev: 1048576", "counts_per_rev: 1"}}, "counts_per_rev: 1", "axes[0].counts_per_rev",
     "more than a tenth of controller.following_error.window"},
    {"friction_100", {{"coulomb: 0.0", "coulomb: 100"}}, "coulomb: 100", "axes[0].friction.coulomb", "leaves nothing of the motor's"},
    {"bus_budget", {{"cycle_rate: 1000 ", "cycle_rate: 4000 "}}, "cycle_rate: 4000 ", "controller.cycle_rate", "the bus cannot carry the cycle"},
    {"node_127", {{"node_id: 3", "node_id: 127"}}, "node_id: 127", "axes[2].node_id", "is the controller's own"},
    {"urdf_folder", {{"urdf: lindelta.urdf", "urdf: /tmp"}}, "urdf: /tmp", "robot.urdf", "'/tmp' is a directory"},
    {"urdf_dev_zero", {{"urdf: lindelta.urdf", "urdf: /dev/zero"}}, "urdf: /dev/zero", "robot.urdf", "'/dev/zero' is a character device"},
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class ConfigCli : public ::testing::TestWithParam<Case> {};

TEST_P(ConfigCli, PlanAndRunExit3WithFileLineKeyAndWriteNothing) {
  const Case& c = GetParam();
  TestDir d(std::string("cfg_") + c.name);
  const std::string config = edited_config(d, "bad.yaml", c.edits);
  const std::string text = read_all(config);
  const std::size_t at = text.find(c.anchor);
  ASSERT_NE(at, std::string::npos) << c.anchor;
  const long line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
  const std::vector<std::vector<std::string>> commands{
      {kCtrl, "plan", "--config", config, "--trajectory", "load-x", "--out", d / "plan.csv"},
      {kCtrl, "run", "--config", config, "--bus", "sim", "--out", d / "out", "--no-plot", "--no-realtime"}};
  for (const auto& args : commands) {
    const CliResult r = run_cli(args);
    EXPECT_EQ(r.status, 3) << args[1] << ": " << r.err;
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    const std::string head = "lindelta_ctrl: " + config + ":" + std::to_string(line) + ": " + c.key + ": ";
    EXPECT_EQ(r.err.rfind(head, 0), 0u) << "expected '" << head << "...', got: " << r.err;
    EXPECT_NE(r.err.find(c.what), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "") << args[1];
  }
  EXPECT_EQ(d.listing(), "bad.yaml lindelta.urdf");
}

INSTANTIATE_TEST_SUITE_P(Rules, ConfigCli, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

}  // namespace
