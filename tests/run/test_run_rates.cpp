// Low cycle rates on the simulated robot: CSP at 100 Hz completes (the
// simulated drive's following-error check compares with the interpolated
// demand, as a drive does, not with the period's end target), and CST runs at
// the lowest rate its gains are accepted for.
#include "run_fixture.hpp"

using namespace lindelta;

namespace {

run::RunResult run_at(double rate, DriveMode mode, const std::string& tag) {
  Setup s = test::shipped_setup();
  s.config.cycle_rate = rate;
  auto o = test::fast_options("load-x", mode, tag);
  o.hooks.keep_rows = false;
  run::RunResult r = run::run(s, o);
  std::filesystem::remove_all(o.out_dir);
  return r;
}

TEST(RunRates, CspAt100HzCompletesWithoutAFalseFollowingError) {
  const run::RunResult r = run_at(100, DriveMode::Csp, "csp100");
  ASSERT_TRUE(r.completed) << r.error;
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(r.report.path.rms_tracking[i], 1e-3) << "motor " << i + 1;
    EXPECT_GT(r.report.path.correlation[i], 0.99) << "motor " << i + 1;
  }
}

TEST(RunRates, CstAt500HzTracksAndCstAt250HzIsRefused) {
  const run::RunResult r = run_at(500, DriveMode::Cst, "cst500");
  ASSERT_TRUE(r.completed) << r.error;
  for (int i = 0; i < 3; ++i) EXPECT_LT(r.report.path.rms_tracking[i], 1e-3) << "motor " << i + 1;
  EXPECT_THROW(run_at(250, DriveMode::Cst, "cst250"), ConfigError);
}

}  // namespace
