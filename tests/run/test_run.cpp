// The full run on the simulated robot: every trajectory in both modes tracks
// its path, and measured torque matches the model's unless the plant differs.
#include <fstream>
#include <ostream>

#include "run_fixture.hpp"

using namespace lindelta;

namespace {

struct Case {
  const char* trajectory;
  DriveMode mode;
};
// How gtest prints a case (else as raw bytes): "load-x CSP".
void PrintTo(const Case& c, std::ostream* os) { *os << c.trajectory << (c.mode == DriveMode::Csp ? " CSP" : " CST"); }

class FullRun : public ::testing::TestWithParam<Case> {};

// Tolerances (mismatch and noise off, the plant is the model). What remains
// between measured and model torque is what a real CiA 402 drive adds: setpoints
// in whole encoder counts (20-bit), linear interpolation over each 1 ms period
// (a piecewise-constant reference velocity), the drive's own position loop
// (CSP, 30 Hz) or the computed-torque law's feedback (CST, kp 2500 / kd 100,
// one cycle of measurement delay), and torque actual in per-mille of the rated
// torque (0.64 mN·m steps). Measured on all six runs: 0.0006–0.0023 N·m RMS
// (≤ 0.8 % of the model's RMS torque), peak ≤ 0.006 N·m, correlation ≥ 0.9994;
// tracking ≤ 0.03 mm RMS (CSP) and ≤ 0.14 mm RMS / 0.46 mm peak (CST).
// A wrong model (20 % mass error, below) is 20× further off than these bounds.
TEST_P(FullRun, TracksThePathAndMeasuredTorqueMatchesTheModel) {
  const Case c = GetParam();
  const std::string tag = std::string(c.trajectory) + (c.mode == DriveMode::Csp ? "-csp" : "-cst");
  const run::RunOptions opt = test::fast_options(c.trajectory, c.mode, tag);
  const run::RunResult r = run::run(test::shipped_setup(), opt);
  ASSERT_TRUE(r.completed) << r.error;
  const run::TorqueComparison& p = r.report.path;
  EXPECT_EQ(p.samples, 2000);  // 2 s at 1 kHz
  const bool csp = c.mode == DriveMode::Csp;
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE("motor " + std::to_string(i + 1));
    EXPECT_GT(p.rms_model[i], 0.2);  // the comparison is about real torque
    EXPECT_LT(p.rms_diff[i], 0.004);
    EXPECT_LT(p.peak_diff[i], 0.012);
    EXPECT_GT(p.correlation[i], 0.999);
    EXPECT_LT(p.rms_tracking[i], csp ? 0.05e-3 : 0.2e-3);
    EXPECT_LT(p.peak_tracking[i], csp ? 0.1e-3 : 0.6e-3);
  }
  EXPECT_EQ(r.report.cycles.ring_drops, 0u);
  EXPECT_EQ(r.report.cycles.torque_clamped, 0u);
  // Every cycle's row is on disk, and the report files exist.
  std::ifstream csv(opt.out_dir + "/run.csv");
  std::size_t lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, r.rows.size() + 1);
  EXPECT_TRUE(std::filesystem::exists(opt.out_dir + "/report.json"));
  std::filesystem::remove_all(opt.out_dir);
}

INSTANTIATE_TEST_SUITE_P(AllPathsBothModes, FullRun,
                         ::testing::Values(Case{"spiral", DriveMode::Csp}, Case{"load-x", DriveMode::Csp},
                                           Case{"load-y", DriveMode::Csp}, Case{"spiral", DriveMode::Cst},
                                           Case{"load-x", DriveMode::Cst}, Case{"load-y", DriveMode::Cst}),
                         [](const auto& info) {
                           std::string n = info.param.trajectory;
                           for (char& ch : n) if (ch == '-') ch = '_';
                           return n + (info.param.mode == DriveMode::Csp ? "_csp" : "_cst");
                         });

// A heavier plant than the model: the report shows the difference.
TEST(FullRun, MassMismatchShowsInTheReport) {
  lindelta::Setup nominal = test::shipped_setup();
  lindelta::Setup heavy = nominal;
  heavy.config.sim.mass_mismatch = 0.2;
  const auto o = test::fast_options("load-x", DriveMode::Csp, "mismatch");
  const run::RunResult a = run::run(nominal, o), b = run::run(heavy, o);
  ASSERT_TRUE(a.completed && b.completed) << a.error << b.error;
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(b.report.path.rms_diff[i], 3.0 * a.report.path.rms_diff[i]) << "motor " << i + 1;
    // About 20 % of the model torque: the plant needs 20 % more of everything.
    EXPECT_NEAR(b.report.path.rms_diff[i] / b.report.path.rms_model[i], 0.2, 0.08) << "motor " << i + 1;
  }
  std::filesystem::remove_all(o.out_dir);
}

TEST(FullRun, TorqueNoiseShowsInTheReport) {
  lindelta::Setup noisy = test::shipped_setup();
  noisy.config.sim.torque_noise = 0.02;
  const auto o = test::fast_options("spiral", DriveMode::Cst, "noise");
  const run::RunResult r = run::run(noisy, o);
  ASSERT_TRUE(r.completed) << r.error;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.report.path.rms_diff[i], 0.02, 0.004) << "motor " << i + 1;
  std::filesystem::remove_all(o.out_dir);
}

}  // namespace
