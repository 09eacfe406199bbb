// What a calibration run adds to the control cycle allocates nothing: the
// calibration trajectory's sample() and the simulated tracker's observe().
#include <gtest/gtest.h>

#include "lindelta/calibrate/calibration_trajectory.hpp"
#include "lindelta/calibrate/poses.hpp"
#include "lindelta/config/load.hpp"
#include "lindelta/sim/tracker.hpp"
#include "support/count_allocations.hpp"

using namespace lindelta;

TEST(CalibrationCycle, AllocatesNothing) {
  const lindelta::Setup s = load_setup(std::string(LINDELTA_SOURCE_DIR) + "/config/calib/model.yaml");
  const std::vector<Vec3> poses = calibrate::workspace_sample(s.robot, 12, 3);
  const calibrate::CalibrationTrajectory t(s.robot, poses, 0.3, s.config.limits);
  sim::Tracker tracker(*s.config.sim.tracker, s.config.axis, 1e-3, 1, poses.size() + 4);
  const long n = static_cast<long>(t.duration() * 1000);
  Vec3 sum = Vec3::Zero();
  test::ThreadAllocationScope scope;
  for (long k = 0; k < n; ++k) {
    const TrajectoryPoint pt = t.sample(k * 1e-3);
    tracker.observe(pt.p, {static_cast<std::int32_t>(k), 0, 0}, true);
    sum += pt.p;
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_GT(n, 5000);
  EXPECT_EQ(tracker.rows().size(), poses.size());  // one measurement per hold
  EXPECT_TRUE(sum.allFinite());
}
