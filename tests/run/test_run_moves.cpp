// The user's own job through the whole run on the simulated robot: pick and
// place cycles planned from where the robot stands, both profiles, both drive
// modes; every move tracked and reported; a job that cannot be planned is
// refused before anything moves, naming the move.
#include <fstream>

#include "lindelta/control/motion_check.hpp"
#include "lindelta/trajectory/moves.hpp"
#include "run_fixture.hpp"

using namespace lindelta;

namespace {

const Vec3 kPick(-0.1525, 0, -0.98), kPlace(0.1525, 0, -0.98);

run::Job pick_place_job(const Setup& setup, Profile profile, int cycles, double margin) {
  run::Job job;
  job.name = "pick-place";
  job.payload = 0.1;
  job.plan = [&setup, profile, cycles, margin](const Robot& robot, const Vec3& P0) {
    PickPlace pp;
    pp.pick = kPick;
    pp.place = kPlace;
    pp.cycles = cycles;
    std::vector<Move> moves{{kPick, 0, 0, 0}};  // from where the robot stands
    const std::vector<Move> cyc = pick_place_moves(pp);
    moves.insert(moves.end(), cyc.begin(), cyc.end());
    MovePlanOptions opt;
    opt.profile = profile;
    opt.limits = motion_limits(setup.config);
    opt.margin = margin;
    return std::make_shared<const MovePlan>(plan_moves(robot, P0, moves, opt));
  };
  return job;
}

struct Case {
  Profile profile;
  DriveMode mode;
};

void PrintTo(const Case& c, std::ostream* os) { *os << to_string(c.profile) << (c.mode == DriveMode::Csp ? " CSP" : " CST"); }

class PickPlaceRun : public ::testing::TestWithParam<Case> {};

// Bounds: measured on these runs (CSP peak 0.10–0.15 mm; CST 1.1–1.7 mm where
// a time-optimal move switches its torque from bound to bound within a cycle
// and the computed-torque law sees the state a period late) with room to spare.
TEST_P(PickPlaceRun, TracksEveryMoveAndReportsIt) {
  const Case c = GetParam();
  const bool csp = c.mode == DriveMode::Csp;
  const std::string tag = std::string(to_string(c.profile)) + (csp ? "-csp" : "-cst");
  run::RunOptions o = test::fast_options("", c.mode, "pp-" + tag);
  const lindelta::Setup setup = test::shipped_setup();
  o.job = pick_place_job(setup, c.profile, 2, csp ? 0.005 : 0.05);
  const run::RunResult r = run::run(setup, o);
  ASSERT_TRUE(r.completed) << r.error;
  EXPECT_EQ(r.report.payload_kg, 0.1);
  EXPECT_EQ(r.report.payload_source, "the job's");
  ASSERT_EQ(r.report.moves.size(), 13u);  // to the pick point, then 2 × 6 moves
  ASSERT_EQ(r.report.move_names.size(), 13u);
  EXPECT_EQ(r.report.move_names[3].substr(0, 6), "move 4");
  for (std::size_t k = 0; k < r.report.moves.size(); ++k) {
    const run::TorqueComparison& p = r.report.moves[k];
    SCOPED_TRACE(r.report.move_names[k]);
    EXPECT_GT(p.samples, 10);
    for (int i = 0; i < 3; ++i) EXPECT_LT(p.peak_tracking[i], csp ? 0.3e-3 : 2.5e-3) << "motor " << i + 1;
  }
  // The model torque is what the motors delivered (the plant is the model)
  // where the comparison is sharp: a smooth (jerk-limited) motion in CSP. A
  // time-optimal motion's torque jumps every few milliseconds, so a period's
  // mean and the model at its middle differ at each jump; CST adds its
  // feedback torque (kp·e of the ~1 mm tracking error) on top.
  const bool sharp = csp && c.profile == Profile::JerkLimited;
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(r.report.path.correlation[i], sharp ? 0.999 : 0.95) << "motor " << i + 1;
    EXPECT_LT(r.report.path.rms_diff[i], (sharp ? 0.05 : 0.3) * r.report.path.rms_model[i]) << "motor " << i + 1;
  }
  const std::string text = run::format_report(r.report);
  EXPECT_NE(text.find("tracking per move"), std::string::npos) << text;
  std::ifstream json(o.out_dir + "/report.json");
  const std::string j((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
  EXPECT_NE(j.find("\"moves\": [{\"name\": \"move 1"), std::string::npos) << j;
  std::printf("%s %s: peak tracking of move 3 %.3f mm\n", to_string(c.profile), csp ? "csp" : "cst",
              1e3 * r.report.moves[3].peak_tracking[0]);
  std::filesystem::remove_all(o.out_dir);
}

INSTANTIATE_TEST_SUITE_P(BothProfilesBothModes, PickPlaceRun,
                         ::testing::Values(Case{Profile::TimeOptimal, DriveMode::Csp},
                                           Case{Profile::JerkLimited, DriveMode::Csp},
                                           Case{Profile::TimeOptimal, DriveMode::Cst},
                                           Case{Profile::JerkLimited, DriveMode::Cst}),
                         [](const auto& i) {
                           return std::string(i.param.profile == Profile::TimeOptimal ? "time_optimal" : "jerk_limited") +
                                  (i.param.mode == DriveMode::Csp ? "_csp" : "_cst");
                         });

TEST(RunRefuses, AJobThatCannotBePlannedNamingTheMove) {
  run::RunOptions o = test::fast_options("", DriveMode::Csp, "pp-unreachable");
  run::Job job;
  job.name = "moves";
  job.plan = [](const Robot& robot, const Vec3& P0) {
    return std::make_shared<const MovePlan>(plan_moves(
        robot, P0, {{Vec3(0, 0, -0.95), 0, 0, 3}, {Vec3(0.8, 0, -0.95), 0, 0, 4}}, MovePlanOptions{}));
  };
  o.job = job;
  const run::RunResult r = run::run(test::shipped_setup(), o);
  EXPECT_FALSE(r.moved);
  EXPECT_NE(r.error.find("refusing to move"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("move 2 (line 4, to [0.8, 0, -0.95])"), std::string::npos) << r.error;
  std::filesystem::remove_all(o.out_dir);
}

}  // namespace
