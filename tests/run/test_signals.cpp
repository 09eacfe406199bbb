// Real signals to a real `lindelta_ctrl run --bus sim` process, one per phase:
// bring-up (the drives answer slowly, the bring-up runs in real time),
// planning (a tiny approach speed makes it long), enabling (the process sends
// itself SIGINT there: the phase lasts a few cycles), moving, and a second
// signal while stopping (the stop made long by its standstill count). Each
// must end with the operator-stop status and a report naming the signal and
// the phase; before enabling no drive is ever enabled, after it every drive
// ends at standstill with its power off.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <thread>

#include "ctrl_process.hpp"

namespace fs = std::filesystem;
using lindelta::test::CtrlProcess;
using lindelta::test::slurp;

namespace {

constexpr int kOperatorStop = 7;  // run/exit_status.hpp

struct SignalRun : ::testing::Test {
  fs::path dir;
  std::string config = std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml";

  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("lindelta-signal-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
           std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir);
  }
  // The shipped config with some lines replaced, next to a copy of the URDF.
  void edit_config(const std::vector<std::pair<std::string, std::string>>& edits) {
    std::string y = slurp(config);
    for (const auto& [from, to] : edits) {
      const auto at = y.find(from);
      ASSERT_NE(at, std::string::npos) << from;
      y.replace(at, from.size(), to);
    }
    fs::copy_file(std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.urdf", dir / "lindelta.urdf");
    config = (dir / "lindelta.yaml").string();
    std::ofstream(config) << y;
  }
  std::vector<std::string> args(std::vector<std::string> extra) const {
    std::vector<std::string> a{LINDELTA_CTRL, "run", "--config", config, "--bus", "sim", "--out", (dir / "out").string(),
                               "--no-plot", "--no-realtime", "--trajectory", "load-x"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  std::string report() const { return slurp((dir / "out" / "report.json").string()); }
};

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// What every run stopped by a signal before any drive was enabled must show.
void expect_stopped_before_motion(const std::string& json, const std::string& signal, const std::string& phase) {
  EXPECT_NE(json.find("\"final_state\": \"aborted\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"cause\": \"operator stop\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"signal\": \"" + signal + "\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"seen_while\": \"" + phase + "\""), std::string::npos) << json;
  EXPECT_NE(json.find("stopped by the operator (" + signal + ") before motion"), std::string::npos) << json;
  EXPECT_EQ(count(json, "\"ever_enabled\": true"), 0) << json;
  EXPECT_EQ(count(json, "\"ever_enabled\": false"), 3) << json;
}

// ... and every run stopped by one once enabling began.
void expect_stopped_at_standstill(const std::string& json, const std::string& signal) {
  EXPECT_NE(json.find("\"final_state\": \"released\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"cause\": \"operator stop\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"signal\": \"" + signal + "\""), std::string::npos) << json;
  EXPECT_EQ(count(json, "\"standstill\": true"), 3) << json;
  EXPECT_EQ(count(json, "\"final_state\": \"switch on disabled\""), 3) << json;
}

TEST_F(SignalRun, SigtermDuringBringUpEndsItAtOnceWithNothingEnabled) {
  // 50 ms per SDO answer: configuring three drives takes seconds of real time.
  CtrlProcess p(args({"--sim-sdo-delay", "0.05"}));
  ASSERT_TRUE(p.wait_for("state: bring-up")) << p.output();
  ASSERT_TRUE(p.wait_for("bring-up: resetting")) << p.output();
  const auto sent = std::chrono::steady_clock::now();
  p.signal(SIGTERM);
  EXPECT_EQ(p.wait(), kOperatorStop) << p.output();
  EXPECT_LT(p.since(sent), 1.0) << "the bring-up ran on after the signal";
  expect_stopped_before_motion(report(), "SIGTERM", "bring-up");
}

TEST_F(SignalRun, SighupDuringPlanningCancelsItEvenWithTheTerminalGone) {
  // An approach at 10 µm/s: tens of millions of samples to check (seconds of planning).
  edit_config({{"  approach_speed: 0.05 ", "  approach_speed: 0.00001 "}});
  CtrlProcess p(args({}));
  ASSERT_TRUE(p.wait_for("state: planning")) << p.output();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  p.close_output();  // the SSH session is gone: every later write fails
  const auto sent = std::chrono::steady_clock::now();
  p.signal(SIGHUP);
  EXPECT_EQ(p.wait(), kOperatorStop);
  EXPECT_LT(p.since(sent), 2.0) << "planning ran on after the signal";
  expect_stopped_before_motion(report(), "SIGHUP", "planning");
}

TEST_F(SignalRun, SigintWhileEnablingStopsEveryDrive) {
  // The process sends itself SIGINT in the first enabling cycle (a real signal, through the kernel).
  CtrlProcess p(args({"--sim-fault", "signal@enabling"}));
  EXPECT_EQ(p.wait(), kOperatorStop) << p.output();
  const std::string json = report();
  EXPECT_NE(json.find("\"seen_while\": \"enabling\""), std::string::npos) << json;
  expect_stopped_at_standstill(json, "SIGINT");
}

TEST_F(SignalRun, SigquitWhileMovingStopsAtStandstillWithThePowerOff) {
  CtrlProcess p(args({}));
  ASSERT_TRUE(p.wait_for("state: moving")) << p.output();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  p.signal(SIGQUIT);
  EXPECT_EQ(p.wait(), kOperatorStop) << p.output();
  const std::string json = report();
  EXPECT_NE(json.find("\"seen_while\": \"moving (approach)\""), std::string::npos) << json;
  expect_stopped_at_standstill(json, "SIGQUIT");
}

TEST_F(SignalRun, ASecondSignalWhileStoppingDoesNotCutTheStopShort) {
  // 1000 cycles at rest before standstill counts: the stop lasts more than 1 s (and
  // may, from the velocity limit, last 1.05 s: the config must give it that long).
  edit_config({{"  standstill_cycles: 20 ", "  standstill_cycles: 1000 "}, {"  standstill_timeout: 1.0 ", "  standstill_timeout: 2.0 "}});
  CtrlProcess p(args({}));
  ASSERT_TRUE(p.wait_for("state: moving")) << p.output();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  p.signal(SIGINT);
  ASSERT_TRUE(p.wait_for("state: stopping")) << p.output();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  p.signal(SIGTERM);
  EXPECT_EQ(p.wait(), kOperatorStop) << p.output();
  const std::string json = report();
  expect_stopped_at_standstill(json, "SIGINT");
  EXPECT_NE(json.find("\"later_signals\": 1"), std::string::npos) << json;
  // Every drive held its stop for the whole standstill count.
  const std::string key = "\"stop_time_s\": ";
  int n = 0;
  for (auto at = json.find(key); at != std::string::npos; at = json.find(key, at + key.size()), ++n)
    EXPECT_GE(std::stod(json.substr(at + key.size())), 0.999) << json;
  EXPECT_EQ(n, 3);
}

}  // namespace
