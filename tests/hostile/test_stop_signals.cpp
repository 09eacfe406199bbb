// Stop signals a hostile user sends at the worst moments: SIGTERM before
// lindelta_ctrl's first instruction (pending in its signal mask: the handlers
// installed first in main() take it), SIGTERM the moment its handler is in
// place, SIGTERM to check-rt while cyclictest runs, and check-rt run by a user
// without real-time rights. Each ends in status 7 (or 0 for the unprivileged
// check) with one line saying so, and nothing left running.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <regex>

#include "cli.hpp"

using namespace lindelta::test;
namespace fs = std::filesystem;

namespace {

const std::string kCtrl = LINDELTA_CTRL;
const std::string kConfig = std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml";

std::vector<std::string> run_args(const std::string& out) {
  return {kCtrl, "run", "--config", kConfig, "--bus", "sim", "--out", out, "--no-plot", "--no-realtime", "--trajectory", "load-x"};
}

// Bit `s` of /proc/PID/status's SigCgt: a handler for signal `s` is installed.
bool catches(pid_t pid, int s) {
  const std::string st = read_all("/proc/" + std::to_string(pid) + "/status");
  std::smatch m;
  if (!std::regex_search(st, m, std::regex("SigCgt:\\s*([0-9a-f]+)"))) return false;
  return (std::stoull(m[1], nullptr, 16) >> (s - 1)) & 1u;
}

// The children of `pid` (from /proc/*/stat's ppid field).
std::vector<pid_t> children(pid_t pid) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = read_all(e.path().string() + "/stat");
    const std::size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    if (rest >> state >> ppid && ppid == pid) out.push_back(std::stoi(name));
  }
  return out;
}

TEST(StopSignals, SigtermBeforeTheFirstInstructionStopsARunTheControlledWay) {
  TestDir d("sig_first");
  const CliResult r = run_cli(run_args(d / "out"), pending({SIGTERM}, SIGTERM));
  EXPECT_EQ(r.status, 7) << r.err;
  EXPECT_NE(r.err.find("stopped by the operator (SIGTERM) before motion"), std::string::npos) << r.err;
  const std::string json = read_all(d / "out/report.json");
  EXPECT_NE(json.find("\"signal\": \"SIGTERM\""), std::string::npos) << json;
  EXPECT_EQ(json.find("\"ever_enabled\": true"), std::string::npos) << "a drive was enabled: " << json;
}

TEST(StopSignals, SigtermBeforeTheFirstInstructionStopsAPlanLeavingNothing) {
  TestDir d("sig_first_plan");
  const CliResult r = run_cli({kCtrl, "plan", "--config", kConfig, "--trajectory", "load-x", "--out", d / "p.csv"},
                              pending({SIGTERM, SIGINT}, SIGINT));
  EXPECT_EQ(r.status, 7) << r.err;
  EXPECT_NE(r.err.find("plan: stopped by SIGINT; nothing was written"), std::string::npos) << r.err;
  EXPECT_EQ(d.listing(), "");
}

TEST(StopSignals, SigtermTheMomentTheHandlerIsInPlaceIsAControlledStop) {
  TestDir d("sig_early");
  for (int trial = 0; trial < 3; ++trial) {
    const std::string out = d / ("out" + std::to_string(trial));
    Cli p(run_args(out));
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!catches(p.pid(), SIGTERM) && std::chrono::steady_clock::now() < give_up)
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    ASSERT_TRUE(catches(p.pid(), SIGTERM)) << "no SIGTERM handler seen in 20 s";
    p.signal(SIGTERM);
    const CliResult r = p.wait();
    EXPECT_EQ(r.status, 7) << "trial " << trial << ": " << r.err;
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("SIGTERM"), std::string::npos) << r.err;
  }
}

TEST(StopSignals, SigtermToCheckRtEndsCyclictestToo) {
  Cli p({kCtrl, "check-rt", "--duration", "20"});
  std::vector<pid_t> kids;
  for (int k = 0; k < 1000 && kids.empty(); ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    kids = children(p.pid());
  }
  ASSERT_EQ(kids.size(), 1u) << "cyclictest never started";
  EXPECT_NE(read_all("/proc/" + std::to_string(kids[0]) + "/cmdline").find("cyclictest"), std::string::npos);
  p.signal(SIGTERM);
  const CliResult r = p.wait();
  EXPECT_EQ(r.status, 7) << r.err;
  EXPECT_NE(r.err.find("check-rt: stopped by SIGTERM; cyclictest was ended too"), std::string::npos) << r.err;
  EXPECT_LT(r.seconds, 10) << "it ran its 20 s to the end";
  EXPECT_NE(::kill(kids[0], 0), 0) << "cyclictest " << kids[0] << " is still running";
  EXPECT_EQ(errno, ESRCH);
}

TEST(StopSignals, CheckRtWithoutRealTimeRightsStillMeasuresLindeltasLoop) {
  // nobody: rtprio 0, no CAP_SYS_NICE; cyclictest refuses to start its measuring thread.
  const CliResult r = run_cli({"/usr/bin/setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", "--inh-caps=-all",
                               kCtrl, "check-rt", "--duration", "0.5"});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("\n  lindelta loop +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+ +500"))) << r.out;
  EXPECT_NE(r.out.find("  cyclictest      did not run: cyclictest exited with status 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rtprio         limit 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("-> 'USER - rtprio 95' in /etc/security/limits.conf"), std::string::npos) << r.out;
}

TEST(StopSignals, HelpListsEveryStopSignalUnderStatus7) {
  const CliResult r = run_cli({kCtrl, "--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("  7  stopped by the operator (SIGINT, SIGTERM, SIGHUP, SIGQUIT)"), std::string::npos) << r.out;
}

}  // namespace
