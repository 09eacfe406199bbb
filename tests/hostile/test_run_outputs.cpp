// `run` as a hostile user runs it: two runs into one --out (together, and
// with --force while the first runs), --bus-log naming one of --out's files
// or a FIFO nobody reads, a plot of a folder whose report.txt is a FIFO, and
// a run whose disk fills: each with its exit status, its message and what is
// left on disk.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "../support/tiny_fs.hpp"
#include "cli.hpp"

using namespace lindelta::test;
namespace fs = std::filesystem;

namespace {

const std::string kCtrl = LINDELTA_CTRL;
const std::string kConfig = std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml";

std::vector<std::string> run_args(const std::string& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> a{kCtrl, "run", "--config", kConfig, "--bus", "sim", "--out", out, "--no-plot", "--no-realtime",
                             "--trajectory", "load-x"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

int data_rows(const std::string& csv) {
  const std::string t = read_all(csv);
  return static_cast<int>(std::count(t.begin(), t.end(), '\n')) - 1;
}

TEST(RunOutputs, TwoRunsStartedTogetherIntoOneNewFolder) {
  TestDir d("run_together");
  Cli a(run_args(d / "out", {"--duration", "0.2"})), b(run_args(d / "out", {"--duration", "0.2"}));
  const CliResult ra = a.wait(), rb = b.wait();
  // Exactly one runs; the other is refused naming the first's pid.
  ASSERT_TRUE((ra.status == 0 && rb.status == 2) || (ra.status == 2 && rb.status == 0))
      << "statuses " << ra.status << " and " << rb.status << "\n" << ra.err << rb.err;
  const CliResult& refused = ra.status == 2 ? ra : rb;
  const pid_t winner = ra.status == 2 ? b.pid() : a.pid();
  EXPECT_NE(refused.err.find("another run is writing into it (pid " + std::to_string(winner) + ")"), std::string::npos)
      << refused.err;
  EXPECT_EQ(refused.err_lines(), 1) << refused.err;
  // The record is one run's: as many rows as its report says, in one run's cycle order.
  const std::string json = read_all(d / "out/report.json");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(json, m, std::regex("\"rows_written\": ([0-9]+)"))) << json;
  EXPECT_EQ(data_rows(d / "out/run.csv"), std::stoi(m[1])) << "run.csv holds another run's rows";
  EXPECT_EQ(d.listing("out"), "report.json report.txt run.csv");
}

TEST(RunOutputs, ForceNeverDeletesARunningRunsFiles) {
  TestDir d("run_force");
  Cli first(run_args(d / "out", {"--duration", "0.2"}));  // its approach alone takes seconds
  ASSERT_TRUE(first.wait_for_output("state: moving")) << first.out_so_far();
  for (const bool force : {false, true}) {
    std::vector<std::string> args = run_args(d / "out");
    if (force) args.push_back("--force");
    const CliResult second = run_cli(args);
    EXPECT_EQ(second.status, 2) << second.err;
    EXPECT_NE(second.err.find("': another run is writing into it (pid " + std::to_string(first.pid()) + ")"),
              std::string::npos)
        << second.err;
    EXPECT_EQ(second.err_lines(), 1) << second.err;
    EXPECT_TRUE(fs::exists(d / "out/run.csv")) << "the running run's record was deleted";
  }
  const CliResult r = first.wait();
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(d.listing("out"), "report.json report.txt run.csv");
  EXPECT_GT(data_rows(d / "out/run.csv"), 200);
  // Once it has ended the folder is free again: --force replaces its files.
  EXPECT_EQ(run_cli(run_args(d / "out", {"--force", "--duration", "0.2", "--no-pace"})).status, 0);
}

TEST(RunOutputs, BusLogThatIsOneOfTheRecordsFilesIsRefused) {
  TestDir d("run_buslog_clash");
  CliResult r = run_cli(run_args(d / "out", {"--bus-log", d / "out/run.csv"}));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--out's " + (d / "out/run.csv") + " is the same file as --bus-log " + (d / "out/run.csv")),
            std::string::npos)
      << r.err;
  r = run_cli(run_args(d / "out", {"--bus-log", kConfig}));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("is the same file as the config"), std::string::npos) << r.err;
  EXPECT_EQ(d.listing(), "") << "refused before --out was created";
  // Beside the record under its own name it is fine.
  r = run_cli(run_args(d / "out", {"--bus-log", d / "out/bus.log", "--duration", "0.2", "--no-pace"}));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(d.listing("out"), "bus.log report.json report.txt run.csv");
}

TEST(RunOutputs, BusLogToAFifoNobodyReadsIsRefusedAtOnce) {
  TestDir d("run_buslog_fifo");
  const std::string fifo = make_fifo(d / "bus.fifo");
  for (const char* pace : {"", "--no-pace"}) {
    std::vector<std::string> extra{"--bus-log", fifo};
    if (*pace) extra.push_back(pace);
    const CliResult r = run_cli(run_args(d / "out", extra), within(20));
    EXPECT_FALSE(r.hung) << "the run froze on the FIFO";
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("--bus-log " + fifo + ": is a FIFO (named pipe), not a regular file"), std::string::npos) << r.err;
  }
  EXPECT_EQ(d.listing(), "bus.fifo");
}

TEST(RunOutputs, PlotWithAFifoAsReportTxtIsRefused) {
  TestDir d("plot_fifo");
  ASSERT_EQ(run_cli(run_args(d / "out", {"--duration", "0.2", "--no-pace"})).status, 0);
  fs::remove(d / "out/report.txt");
  make_fifo(d / "out/report.txt");
  const CliResult r = run_cli({kCtrl, "plot", d / "out"}, within(20));
  EXPECT_FALSE(r.hung) << "plot waited on the FIFO";
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("plot: " + (d / "out/report.txt") + ": is a FIFO (named pipe), not a regular file"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(d.listing("out"), "report.json report.txt run.csv");  // no torque.png
}

TEST(RunOutputs, AfterADiskFullRunStdoutListsOnlyTheFilesWritten) {
  LINDELTA_TINY_FS(fs, "run_cli_full");
  const CliResult r = run_cli(run_args(fs.path().string(), {"--no-pace"}));
  EXPECT_EQ(r.status, 8) << r.err;
  EXPECT_NE(r.err.find(fs.file("run.csv") + ": No space left on device"), std::string::npos) << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("record: ([^\n]*)"))) << r.out;
  const std::string listed = m[1];
  for (const char* name : {"run.csv", "report.txt", "report.json"}) {
    const bool there = std::filesystem::exists(fs.file(name));
    EXPECT_EQ(listed.find(fs.file(name)) != std::string::npos, there) << name << " listed: " << listed;
  }
  EXPECT_TRUE(std::filesystem::exists(fs.file("run.csv")));
}

}  // namespace
