// Supervision in CST, where the drive only applies torque and nobody else
// watches the following error: a plant far from the model (twice its masses,
// or heavy friction it does not know) used to complete with tens of mm of
// tracking error; now the run stops as soon as |d_ref − d| stays beyond the
// window for longer than the time, and every drive ends at standstill.
#include <cmath>

#include "lindelta/control/following_error.hpp"
#include "run_fixture.hpp"

using namespace lindelta;

namespace {

TEST(FollowingErrorMonitor, FiresAfterTheTimeAboveTheWindowAndNotBefore) {
  FollowingErrorMonitor m({0.004, 0.01}, 1e-3);  // 4 mm for more than 10 cycles
  ASSERT_EQ(m.limit_cycles(), 10);
  const Vec3 ref(0.5, 0.5, 0.5);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(m.update(ref, Vec3(0.5, 0.5 - 0.0041, 0.5)), -1) << k;
  EXPECT_EQ(m.update(ref, Vec3(0.5, 0.5 - 0.0041, 0.5)), 1);  // the 11th cycle: longer than 10 ms
  EXPECT_NEAR(m.error(1), 0.0041, 1e-12);
  m.reset();
  for (int k = 0; k < 10; ++k) m.update(ref, Vec3(0.5, 0.5, 0.5 + 0.005));
  EXPECT_EQ(m.update(ref, Vec3(0.5, 0.5, 0.5 + 0.0039)), -1);  // back within the window: the count restarts
  for (int k = 0; k < 10; ++k) EXPECT_EQ(m.update(ref, Vec3(0.5, 0.5, 0.5 + 0.005)), -1);
  EXPECT_EQ(m.update(ref, Vec3(0.5, 0.5, 0.5 + 0.005)), 2);
  FollowingErrorMonitor n({0.004, 0.0}, 1e-3);  // time 0: the first cycle beyond the window
  EXPECT_EQ(n.update(ref, Vec3(std::nan(""), 0.5, 0.5)), 0);  // a NaN is never within the window
}

struct Mismatch {
  const char* what;
  double mass_mismatch, friction_coulomb;
};

void PrintTo(const Mismatch& m, std::ostream* os) { *os << m.what; }

class CstSupervision : public ::testing::TestWithParam<Mismatch> {};

TEST_P(CstSupervision, AFarOffPlantStopsTheRunAtTheWindow) {
  const Mismatch m = GetParam();
  lindelta::Setup setup = test::shipped_setup();
  setup.config.sim.mass_mismatch = m.mass_mismatch;
  setup.config.sim.friction = m.friction_coulomb > 0;
  setup.config.sim.friction_coulomb = m.friction_coulomb;
  const double window = setup.config.following_error.window;
  auto o = test::fast_options("load-x", DriveMode::Cst, std::string("supervision-") + m.what);
  const run::RunResult r = run::run(setup, o);
  EXPECT_FALSE(r.completed);
  EXPECT_EQ(r.cause, run::Cause::FollowingError) << r.error;
  EXPECT_EQ(r.status, run::ExitStatus::FaultStop);
  EXPECT_NE(r.error.find("following error"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("(CST)"), std::string::npos) << r.error;
  EXPECT_GT(r.report.lifecycle.node, 0);
  // Stopped at the window, not tens of mm later: the largest error recorded is
  // the window plus what one 10 ms detection time and the stop add.
  double peak = 0;
  for (int i = 0; i < 3; ++i) peak = std::max(peak, r.report.motion.peak_tracking[i]);
  EXPECT_GT(peak, window);
  EXPECT_LT(peak, window + 0.002);
  for (const run::DriveStopReport& d : r.report.lifecycle.drives) {
    EXPECT_TRUE(d.standstill) << "node " << d.node;
    EXPECT_EQ(d.final_state, "switch on disabled") << "node " << d.node;
  }
  EXPECT_EQ(r.final_state, run::LifecycleState::Released);
  // The same plant with a window wide enough: the run completes (the supervision follows its config).
  setup.config.following_error.window = 0.2;
  const run::RunResult wide = run::run(setup, o);
  EXPECT_TRUE(wide.completed) << wide.error;
  std::filesystem::remove_all(o.out_dir);
}

INSTANTIATE_TEST_SUITE_P(Plants, CstSupervision,
                         ::testing::Values(Mismatch{"twice_the_mass", 1.0, 0.0}, Mismatch{"heavy_friction", 0.0, 0.8}),
                         [](const auto& info) { return std::string(info.param.what); });

// Issue: a plant far lighter than the model (mass_mismatch -0.9) made the CST
// law chatter at up to 2.7 m/s while the following error stayed inside its
// window, and nothing stopped it. The measured speed is supervised: the run
// stops as the first slider passes the limit, names it, and ends at standstill.
TEST(Overspeed, AChatteringCstLawIsStoppedAtTheSpeedLimit) {
  lindelta::Setup setup = test::shipped_setup();
  setup.config.sim.mass_mismatch = -0.9;
  auto o = test::fast_options("load-x", DriveMode::Cst, "overspeed");
  const run::RunResult r = run::run(setup, o);
  EXPECT_FALSE(r.completed);
  EXPECT_EQ(r.cause, run::Cause::Overspeed) << r.error;
  EXPECT_EQ(r.status, run::ExitStatus::FaultStop);
  EXPECT_NE(r.error.find("above the supervision limit 1.25 m/s"), std::string::npos) << r.error;
  EXPECT_GT(r.report.lifecycle.node, 0);
  double peak = 0;  // the speed the stop began at: the limit, not 2.7 m/s
  for (const run::DriveStopReport& d : r.report.lifecycle.drives) {
    EXPECT_TRUE(d.standstill) << "node " << d.node;
    EXPECT_EQ(d.final_state, "switch on disabled") << "node " << d.node;
    peak = std::max(peak, d.stop_speed);
  }
  EXPECT_GT(peak, 1.25);
  EXPECT_LT(peak, 1.6);
  std::filesystem::remove_all(o.out_dir);
}

TEST(Overspeed, TheLimitIsTheConfigsAndANormalRunNeverReachesIt) {
  lindelta::Setup setup = test::shipped_setup();
  for (const DriveMode mode : {DriveMode::Csp, DriveMode::Cst}) {
    auto o = test::fast_options("load-y", mode, "overspeed-normal");
    const run::RunResult r = run::run(setup, o);
    EXPECT_TRUE(r.completed) << r.error;
    std::filesystem::remove_all(o.out_dir);
  }
  // A limit below what the path asks: stopped on the path, in CSP too.
  setup.config.overspeed = 0.05;
  auto o = test::fast_options("load-x", DriveMode::Csp, "overspeed-low");
  const run::RunResult r = run::run(setup, o);
  EXPECT_EQ(r.cause, run::Cause::Overspeed) << r.error;
  EXPECT_NE(r.error.find("above the supervision limit 0.05 m/s"), std::string::npos) << r.error;
  EXPECT_EQ(r.status, run::ExitStatus::FaultStop);
  std::filesystem::remove_all(o.out_dir);
}

}  // namespace
