// `plan` as a hostile user runs it: a FIFO as --out, two outputs that are one
// file, an output that is an input, SIGTERM in the middle of a 0.5 GB plan, a
// plan refused half way, an unknown flag, --cycles spelled oddly. Each: the
// exit status, the one line on stderr, and nothing partial on disk.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli.hpp"

using namespace lindelta::test;
namespace fs = std::filesystem;

namespace {

const std::string kCtrl = LINDELTA_CTRL;
const std::string kConfig = std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml";

std::vector<std::string> plan(std::vector<std::string> extra) {
  std::vector<std::string> a{kCtrl, "plan", "--config", kConfig};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

void expect_one_line(const CliResult& r, int status, const std::string& text) {
  EXPECT_FALSE(r.hung) << "hung: killed after " << r.seconds << " s";
  EXPECT_EQ(r.status, status) << r.err;
  EXPECT_EQ(r.err_lines(), 1) << r.err;
  EXPECT_NE(r.err.find(text), std::string::npos) << "no '" << text << "' in: " << r.err;
}

TEST(PlanOutputs, FifoAsOutIsRefusedAtOnceAndLeftAlone) {
  TestDir d("plan_fifo");
  const std::string fifo = make_fifo(d / "plan.csv");  // nobody ever reads it
  const CliResult r = run_cli(plan({"--trajectory", "load-x", "--out", fifo}), within(20));
  expect_one_line(r, 2, "--out " + fifo + ": is a FIFO (named pipe), not a regular file");
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(d.listing(), "plan.csv");  // no plan.csv.tmp either
}

TEST(PlanOutputs, ScalingAndOutTheSameFileAreRefusedBeforePlanning) {
  TestDir d("plan_same");
  const std::string job_flags[] = {"--pick-place", "--pick", "0,0,-0.9", "--place", "0.1,0,-0.9"};
  std::vector<std::string> job(std::begin(job_flags), std::end(job_flags));
  auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> a = job;
    a.insert(a.end(), more.begin(), more.end());
    return plan(a);
  };
  expect_one_line(run_cli(with({"--scaling", d / "x.csv", "--out", d / "x.csv"})), 2,
                  "--scaling " + (d / "x.csv") + " is the same file as --out " + (d / "x.csv"));
  // The scaling's plot (FILE.png beside it) is an output too.
  expect_one_line(run_cli(with({"--scaling", d / "s.csv", "--out", d / "s.png"})), 2, "--scaling's plot");
  // A symlink to the plan is the plan.
  { std::ofstream(d / "real.csv") << "keep\n"; }
  fs::create_symlink(d / "real.csv", d / "link.csv");
  expect_one_line(run_cli(with({"--scaling", d / "link.csv", "--out", d / "real.csv"})), 2, "is the same file as");
  // One output is the other's temporary file.
  expect_one_line(run_cli(with({"--scaling", d / "p.csv.tmp", "--out", d / "p.csv"})), 2, "temporary file");
  EXPECT_EQ(read_all(d / "real.csv"), "keep\n");
  EXPECT_EQ(d.listing(), "link.csv real.csv");
}

TEST(PlanOutputs, AnOutputThatIsAnInputIsRefused) {
  TestDir d("plan_input");
  const std::string config = edited_config(d, "lindelta.yaml", {});
  const std::string before = read_all(d / "lindelta.urdf");
  CliResult r = run_cli({kCtrl, "plan", "--config", config, "--trajectory", "load-x", "--out", d / "lindelta.urdf"});
  expect_one_line(r, 2, "is the same file as its URDF");
  r = run_cli({kCtrl, "plan", "--config", config, "--trajectory", "load-x", "--out", config});
  expect_one_line(r, 2, "is the same file as the config");
  EXPECT_EQ(read_all(d / "lindelta.urdf"), before);
  EXPECT_EQ(d.listing(), "lindelta.urdf lindelta.yaml");
}

TEST(PlanOutputs, SigtermMidWriteLeavesNoTemporaryFile) {
  TestDir d("plan_term");
  // An hour at 1 MHz: 3.6e9 rows, gigabytes; it is stopped long before.
  Cli p(plan({"--trajectory", "load-x", "--duration", "3600", "--rate", "1000000", "--out", d / "big.csv"}),
        within(30));
  const auto grown = [&] {
    std::error_code ec;
    return fs::exists(d / "big.csv.tmp", ec) && fs::file_size(d / "big.csv.tmp", ec) > (1u << 20);
  };
  for (int k = 0; k < 2000 && !grown(); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(grown()) << "the plan never reached 1 MB";
  p.signal(SIGTERM);
  const CliResult r = p.wait();
  expect_one_line(r, 7, "plan: stopped by SIGTERM; nothing was written");
  EXPECT_EQ(d.listing(), "");
}

TEST(PlanOutputs, PlanRefusedHalfWayLeavesNothing) {
  TestDir d("plan_refused");
  // A narrower travel: load-x leaves it at 1.84 s, after 1840 rows were written.
  const std::string config = edited_config(d, "narrow.yaml", {{"position: [0.30, 0.90]", "position: [0.30, 0.64]"}});
  const CliResult r = run_cli({kCtrl, "plan", "--config", config, "--trajectory", "load-x", "--out", d / "p.csv"});
  expect_one_line(r, 5, "trajectory 'load-x' fails at t = 1.84 s, chain 1: outside rail travel");
  EXPECT_EQ(d.listing(), "lindelta.urdf narrow.yaml");
}

TEST(PlanOutputs, UnknownFlagIsNamedBeforeAMissingOut) {
  expect_one_line(run_cli({kCtrl, "plan", "--bogus"}), 2, "The following argument was not expected: --bogus");
  expect_one_line(run_cli({kCtrl, "plan", "--trajectory", "load-x", "--bogus", "x"}), 2, "not expected: --bogus x");
  expect_one_line(run_cli({kCtrl, "plan", "--trajectory", "load-x"}), 2, "--out is required");
}

TEST(PlanOutputs, CyclesAsAnExponentIsACountAndAWordIsNot) {
  TestDir d("plan_cycles");
  const auto cycles = [&](const std::string& v) {
    return run_cli(plan({"--pick-place", "--pick", "0,0,-0.9", "--place", "0.1,0,-0.9", "--cycles", v, "--out", d / "c.csv"}));
  };
  expect_one_line(cycles("abc"), 2, "--cycles: 'abc' is not a number");
  expect_one_line(cycles("1.5"), 2, "--cycles: must be a whole number (got 1.5)");
  expect_one_line(cycles("1e6"), 2, "--cycles: must be in [1, 100000] (a whole number) (got 1e+06)");
  const CliResult r = cycles("2e0");  // an exponent is a number like any other
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("2 cycles of"), std::string::npos) << r.out;
  EXPECT_EQ(d.listing(), "c.csv");
}

}  // namespace
