// A full disk mid-motion: the run stops the drives (quick stop, then
// disabled), says which file and why, ends with the write-error status, and
// run.csv holds whole rows only. On a real 64 KiB tmpfs.
#include <fstream>

#include "../support/tiny_fs.hpp"
#include "lindelta/canopen/cia402.hpp"
#include "run_fixture.hpp"

using namespace lindelta;
using canopen::Cia402State;

namespace {

TEST(RunOnAFullDisk, StopsTheMotionAndKeepsWholeRows) {
  LINDELTA_TINY_FS(fs, "run");
  auto o = test::fast_options("load-x", DriveMode::Csp, "fulldisk");
  o.out_dir = fs.path().string();
  o.hooks.keep_rows = false;
  bool enabled = false, quick_stopped[3] = {false, false, false};
  std::array<Cia402State, 3> last{};
  o.hooks.on_cycle = [&](const run::CycleView& v) {
    sim::Rig* rig = v.rig;
    for (int i = 0; i < 3; ++i) {
      const sim::SimDrive& d = rig->drive(i);
      enabled = enabled || d.state() == Cia402State::OperationEnabled;
      quick_stopped[i] = quick_stopped[i] || (d.last_sync().controlword & 0x86) == 0x02;
      last[static_cast<std::size_t>(i)] = d.state();
    }
  };
  const run::RunResult r = run::run(test::shipped_setup(), o);
  EXPECT_TRUE(r.moved);
  EXPECT_TRUE(enabled);
  EXPECT_FALSE(r.completed);
  EXPECT_EQ(r.status, run::ExitStatus::WriteError);
  EXPECT_NE(r.error.find(o.out_dir + "/run.csv: No space left on device"), std::string::npos) << r.error;
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(quick_stopped[i]) << "drive " << i + 1;
    const Cia402State s = last[static_cast<std::size_t>(i)];  // power off at the end
    EXPECT_TRUE(s == Cia402State::SwitchOnDisabled || s == Cia402State::ReadyToSwitchOn)
        << "drive " << i + 1 << ": " << canopen::to_string(s);
  }
  // What reached the disk: the header and whole rows, as many as the report says.
  std::ifstream f(o.out_dir + "/run.csv", std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  std::size_t lines = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line); ++lines)
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 27) << "line " << lines + 1 << ": " << line;
  EXPECT_GT(lines, 100u);
  EXPECT_EQ(r.report.rows_written, lines - 1);
  EXPECT_LT(r.report.rows_written, r.report.rows_seen);  // the statistics went on after the disk filled
}

}  // namespace
