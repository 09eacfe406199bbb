// The poses to measure and the calibration trajectory: designed poses are
// inside the workspace, spread, and identify better than as many uniform ones;
// the trajectory holds each pose at rest, moves rest to rest with exact
// derivatives, and passes the run's whole-motion check.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "lindelta/calibrate/calibration_trajectory.hpp"
#include "lindelta/calibrate/error.hpp"
#include "lindelta/calibrate/holds.hpp"
#include "lindelta/calibrate/poses.hpp"
#include "lindelta/config/load.hpp"
#include "lindelta/control/motion_check.hpp"

using namespace lindelta;
using namespace lindelta::calibrate;

namespace {

const Setup& model() {
  static const Setup s = load_setup(std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml");
  return s;
}


TEST(PoseDesign, SpreadInsideTheWorkspaceAndBetterThanUniform) {
  const PoseDesign d = design_poses(model(), 40);
  ASSERT_EQ(d.poses.size(), 40u);
  for (std::size_t a = 0; a < d.poses.size(); ++a) {
    EXPECT_TRUE(in_workspace(model().robot, d.poses[a])) << a;
    for (std::size_t b = 0; b < a; ++b) EXPECT_GE((d.poses[a] - d.poses[b]).norm(), d.spacing) << a << " " << b;
  }
  fmt::print("40 designed poses: σ_min {:.3f} mm/mm, condition {:.1f}; 40 uniform: {:.3f}, {:.1f}; spacing {:.0f} mm\n",
             d.sigma_min, d.condition, d.sigma_min_random, d.condition_random, d.spacing * 1e3);
  EXPECT_GT(d.sigma_min, 1.5 * d.sigma_min_random);
  EXPECT_LT(d.condition, d.condition_random);
  EXPECT_GT(d.spacing, 0.02);
  // The same seed, the same poses.
  EXPECT_EQ(design_poses(model(), 40).poses, d.poses);
  EXPECT_THROW(design_poses(model(), 3), CalibrateError);
}

TEST(PoseDesign, TourIsShorterThanTheDesignOrder) {
  const std::vector<Vec3> p = workspace_sample(model().robot, 50, 4);
  const auto length = [](const std::vector<Vec3>& q) {
    double s = 0;
    for (std::size_t k = 1; k < q.size(); ++k) s += (q[k] - q[k - 1]).norm();
    return s;
  };
  const std::vector<Vec3> t = tour(p);
  EXPECT_LT(length(t), 0.5 * length(p));
  EXPECT_TRUE(std::is_permutation(t.begin(), t.end(), p.begin(), p.end()));
}

TEST(PosesFile, RoundTripsAndRefusesBadRows) {
  const std::vector<Vec3> p = workspace_sample(model().robot, 5, 9);
  const std::string path = testing::TempDir() + "/poses.csv";
  { std::ofstream(path) << poses_csv(p); }
  EXPECT_EQ(read_poses(path), p);
  { std::ofstream(path) << "x,y,z\n0,0,-0.9\n0,inf,-0.9\n"; }
  try {
    read_poses(path);
    ADD_FAILURE();
  } catch (const CalibrateError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":3: y is not a finite number ('inf')");
  }
}

TEST(CalibrationTrajectory, HoldsEachPoseAndMovesRestToRest) {
  const std::vector<Vec3> p = design_poses(model(), 12).poses;
  const CalibrationTrajectory t(model().robot, p, 0.5, model().config.limits);
  double moves = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double a = t.hold_start(k);
    for (const double f : {0.0, 0.5, 1.0}) {
      const TrajectoryPoint pt = t.sample(a + f * 0.5 * (1 - 1e-9));
      EXPECT_EQ(pt.p, p[k]);
      EXPECT_EQ(pt.v.norm(), 0.0);
    }
    if (k > 0) moves += t.hold_start(k) - t.hold_start(k - 1) - 0.5;
  }
  EXPECT_NEAR(t.duration(), 12 * 0.5 + moves, 1e-12);
  // Exact derivatives: central differences of p and v.
  double worst = 0;
  for (double s = 0.01; s < t.duration(); s += 0.0371) {
    const double h = 1e-6;
    const TrajectoryPoint a = t.sample(s - h), b = t.sample(s + h), c = t.sample(s);
    worst = std::max({worst, ((b.p - a.p) / (2 * h) - c.v).norm(), ((b.v - a.v) / (2 * h) - c.a).norm() * 1e-2});
  }
  EXPECT_LT(worst, 1e-6);
  // The run's check at every cycle, and a motion planned to it from elsewhere.
  EXPECT_FALSE(check_motion(model().robot, t, 1000, motion_limits(model().config)).has_value());
  EXPECT_NO_THROW(plan_motion(model().robot, Vec3(0, 0, -0.85), t, -1, 1000, motion_limits(model().config)));
  EXPECT_NE(t.part(t.hold_start(3) + 0.1).find("pose 4 of 12"), std::string::npos);
}

TEST(CalibrationTrajectory, RefusesAPoseTheRobotCannotReach) {
  try {
    CalibrationTrajectory(model().robot, {Vec3(0, 0, -0.9), Vec3(0, 0, -2.0)}, 1.0, model().config.limits);
    ADD_FAILURE();
  } catch (const CalibrateError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("pose 2 (0.0000, 0.0000, -2.0000) m: unreachable", 0), 0u) << e.what();
  }
}

TEST(Holds, TheSlidersReadWhileTheReferenceStoodStill) {
  // A run.csv of two holds (0.5 s) and a move between, with a settling slider.
  std::string text = "cycle,t,phase,x_ref,y_ref,z_ref,d1,d2,d3\n";
  int cycle = 0;
  for (double t = 0; t < 1.6; t += 0.001) {
    const bool first = t < 0.5, second = t > 1.1;
    const double x = first ? 0.0 : second ? 0.1 : 0.1 * (t - 0.5) / 0.6;
    const double settle = first ? 1e-4 * std::exp(-t / 0.02) : 0.0;
    text += fmt::format("{},{},path,{},0,-0.9,{},0.5,0.6\n", cycle++, t, x, 0.4 + x + settle);
  }
  const std::string path = testing::TempDir() + "/run.csv";
  { std::ofstream(path) << "cycle,t,phase,x_ref,y_ref,z_ref,d1,d2,d3\n0,-0.1,hold,0,0,0,0.4,0.5,0.6\n" + text.substr(text.find('\n') + 1); }
  const std::vector<Hold> h = read_holds(path, 0.4);
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0].ref, Vec3(0, 0, -0.9));
  EXPECT_NEAR(h[0].d.x(), 0.4, 1e-9);  // the second half: settled
  EXPECT_NEAR(h[1].d.x(), 0.5, 1e-12);
  EXPECT_NEAR(h[1].ref.x(), 0.1, 1e-12);
  EXPECT_EQ(holds_csv(h, Vec3::Constant(0.3)).substr(0, 45), "pose,x_ref,y_ref,z_ref,d1,d2,d3,home1,home2,h");
  // A run without holds that long.
  EXPECT_THROW(read_holds(path, 2.0), CalibrateError);
}

}  // namespace
