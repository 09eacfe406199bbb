// `lindelta_ctrl run --bus sim --bus-log FILE` as a real process: the log
// parses back line by line, holds one SYNC per cycle of the report (1 ms apart
// in the simulated bus's time), every drive's RPDO and TPDO each cycle, the
// bring-up's NMT reset and the release's NMT pre-operational, is the same for
// the same run, and can-utils' log2long reads all of it.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <thread>

#include "ctrl_process.hpp"
#include "lindelta/can/bus_log.hpp"
#include "lindelta/can/inproc_bus.hpp"
#include "lindelta/run/bus_log_file.hpp"

namespace fs = std::filesystem;
using lindelta::can::Frame;
using lindelta::can::Nanos;
using lindelta::test::CtrlProcess;
using lindelta::test::slurp;

namespace {

struct BusLogRun : ::testing::Test {
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("lindelta-buslog-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
           std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir);
  }
  // Runs load-x unpaced with a bus log; returns the exit status.
  int run(const std::string& name, std::vector<std::string> extra = {}) {
    std::vector<std::string> a{LINDELTA_CTRL, "run", "--config", std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml",
                               "--bus", "sim", "--out", (dir / name).string(), "--bus-log", (dir / (name + ".log")).string(),
                               "--no-plot", "--no-realtime", "--no-pace", "--trajectory", "load-x", "--duration", "0.3",
                               "--dwell", "0.05"};
    a.insert(a.end(), extra.begin(), extra.end());
    CtrlProcess p(a);
    // wait() stops reading after 1 s without output (a slow build's motion): read up to the last line first.
    p.wait_for("lifecycle: ", 300);
    const int status = p.wait();
    output = p.output();
    return status;
  }
  // Every line of the log, parsed.
  std::vector<Frame> frames(const std::string& name) {
    std::vector<Frame> out;
    std::istringstream in(slurp((dir / (name + ".log")).string()));
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      Frame f;
      EXPECT_TRUE(lindelta::can::parse_candump(line.c_str(), f)) << "line " << n << ": " << line;
      EXPECT_NE(line.find(") sim "), std::string::npos) << "line " << n << ": " << line;
      out.push_back(f);
    }
    return out;
  }
  long long report_cycles(const std::string& name) {
    const std::string json = slurp((dir / name / "report.json").string());
    const std::string key = "\"cycles\": {\"count\": ";
    const auto at = json.find(key);
    return at == std::string::npos ? -1 : std::atoll(json.c_str() + at + key.size());
  }
  std::string output;
};

TEST_F(BusLogRun, EveryFrameOfTheRunOnRecord) {
  ASSERT_EQ(run("a"), 0) << output;
  const std::vector<Frame> f = frames("a");
  const long long cycles = report_cycles("a");
  ASSERT_GT(cycles, 1000) << output;
  EXPECT_NE(output.find("bus log: " + (dir / "a.log").string() + ": " + std::to_string(f.size()) + " frames"),
            std::string::npos)
      << output;
  std::map<std::uint32_t, long long> per_id;
  Nanos last_sync{-1}, t_prev{0};
  long long sync_gaps_off = 0;
  for (const Frame& x : f) {
    ++per_id[x.id];
    EXPECT_GE(x.timestamp, t_prev) << "time goes back at id " << x.id;
    t_prev = x.timestamp;
    if (x.id == 0x080) {
      EXPECT_EQ(x.len, 0);
      if (last_sync.count() >= 0 && x.timestamp - last_sync != Nanos{1'000'000}) ++sync_gaps_off;
      last_sync = x.timestamp;
    }
  }
  EXPECT_EQ(per_id[0x080], cycles) << "one SYNC per cycle";
  EXPECT_EQ(sync_gaps_off, 0) << "SYNCs not 1 ms apart in the simulated bus's time";
  for (std::uint32_t node = 1; node <= 3; ++node) {
    EXPECT_EQ(per_id[0x200 + node], cycles) << "RPDO of node " << node;  // sent
    EXPECT_EQ(per_id[0x180 + node], cycles) << "TPDO of node " << node;  // received
    EXPECT_GT(per_id[0x600 + node], 10) << "SDO requests to node " << node;
    EXPECT_EQ(per_id[0x580 + node], per_id[0x600 + node]) << "an SDO answer for every request, node " << node;
    EXPECT_GT(per_id[0x700 + node], 2) << "boot-up and heartbeats of node " << node;
  }
  EXPECT_GT(per_id[0x77F], 2) << "the master's heartbeat (node 127)";
  // NMT reset communication first (a homing reference survives it), enter pre-operational last for each drive.
  ASSERT_GE(f.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(f[i].id, 0u);
    EXPECT_EQ(f[i].data[0], 0x82);
    EXPECT_EQ(f[i].data[1], i + 1);
  }
  int preop = 0;
  for (const Frame& x : f)
    if (x.id == 0 && x.data[0] == 0x80) ++preop;
  EXPECT_EQ(preop, 3);

  // The simulated bus runs in virtual time: the same run, the same log.
  ASSERT_EQ(run("b"), 0) << output;
  EXPECT_EQ(slurp((dir / "a.log").string()), slurp((dir / "b.log").string()));

  // can-utils (installed by tools/setup.sh) reads every line.
  std::FILE* p = ::popen(("log2long < " + (dir / "a.log").string() + " 2>&1").c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::size_t lines = 0;
  bool sync_seen = false;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p)) {
    ++lines;
    sync_seen = sync_seen || std::string(buf).find("  sim       080   [0]") != std::string::npos;
  }
  ASSERT_EQ(::pclose(p), 0) << "log2long (can-utils) failed";
  EXPECT_EQ(lines, f.size());
  EXPECT_TRUE(sync_seen);
}

// A fault stop is on record: the EMCY the drive sent, and the stop after it.
TEST_F(BusLogRun, AFaultStopIsOnRecord) {
  EXPECT_EQ(run("f", {"--sim-fault", "emcy:2@path"}), 6) << output;  // fault stop
  const std::vector<Frame> f = frames("f");
  std::size_t emcy = f.size();
  for (std::size_t i = 0; i < f.size() && emcy == f.size(); ++i)
    if (f[i].id == 0x082 && f[i].len == 8 && (f[i].data[0] | f[i].data[1]) != 0) emcy = i;
  ASSERT_LT(emcy, f.size()) << "no EMCY of node 2 in the log";
  int syncs_after = 0, preop = 0;
  for (std::size_t i = emcy; i < f.size(); ++i) {
    syncs_after += f[i].id == 0x080;
    preop += f[i].id == 0 && f[i].data[0] == 0x80;
  }
  EXPECT_GT(syncs_after, 0) << "the stop is cycled after the EMCY";
  EXPECT_EQ(preop, 3);
}

TEST_F(BusLogRun, AFileThatCannotBeWrittenIsExit8) {
  CtrlProcess p({LINDELTA_CTRL, "run", "--config", std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml", "--bus",
                 "sim", "--out", (dir / "x").string(), "--bus-log", (dir / "no" / "such" / "x.log").string(),
                 "--no-plot", "--no-realtime", "--no-pace"});
  EXPECT_EQ(p.wait(), 8) << p.output();
}

// A disk that fills up: the run goes on (the frames are emptied into nothing),
// the file is named with the system's words, and the exit status is 8.
TEST_F(BusLogRun, AFullDiskIsNamedAndExit8) {
  CtrlProcess p({LINDELTA_CTRL, "run", "--config", std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml", "--bus",
                 "sim", "--out", (dir / "full").string(), "--bus-log", "/dev/full", "--no-plot", "--no-realtime",
                 "--no-pace", "--trajectory", "load-x", "--duration", "0.3", "--dwell", "0.05"});
  EXPECT_TRUE(p.wait_for("error: bus log not written: /dev/full: No space left on device", 300)) << p.output();
  EXPECT_EQ(p.wait(), 8) << p.output();
  EXPECT_NE(slurp((dir / "full" / "report.json").string()).find("\"bus_log\": \"/dev/full\""), std::string::npos);
}

TEST(BusLogFile, WritesEverythingAtFinishAndNamesAWriteError) {
  lindelta::can::InProcBus hub;
  auto& a = hub.endpoint("a");
  auto& b = hub.endpoint("b");
  const std::string path = ::testing::TempDir() + "lindelta_bus_log_file_test.log";
  {
    lindelta::run::BusLogFile log(a, path, "can7", false, 64);
    hub.set_time(std::chrono::milliseconds(1500));
    for (int i = 0; i < 40; ++i) log.bus().send(lindelta::can::make_frame(0x201, 1, {static_cast<std::uint8_t>(i)}));
    b.send(lindelta::can::make_frame(0x181, 2, {0x37, 0x12}));
    Frame f;
    ASSERT_EQ(log.bus().poll(f), lindelta::can::RecvStatus::Ok);
    log.finish();
    log.bus().send(lindelta::can::make_frame(0x080, 0));  // after finish: not logged
    EXPECT_FALSE(log.failed()) << log.error();
    EXPECT_EQ(log.frames_written(), 41u);
    EXPECT_EQ(log.dropped(), 0u);
  }
  const std::string text = slurp(path);
  EXPECT_EQ(text.find("(1.500000) can7 201#00\n"), 0u) << text;
  EXPECT_NE(text.find("(1.500000) can7 181#3712\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("080#"), std::string::npos) << text;
  std::remove(path.c_str());

  lindelta::run::BusLogFile full(a, "/dev/full", "can7", false, 64);
  for (int i = 0; i < 200; ++i) {
    full.bus().send(lindelta::can::make_frame(0x201, 8));
    while (full.backlog() > full.capacity() / 2) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  full.finish();
  EXPECT_TRUE(full.failed());
  EXPECT_EQ(full.error(), "/dev/full: No space left on device");
  EXPECT_EQ(full.dropped(), 0u) << "the ring is still emptied";
  EXPECT_THROW(lindelta::run::BusLogFile(a, "/nonexistent/dir/x.log", "can7", false), std::runtime_error);
}

}  // namespace
