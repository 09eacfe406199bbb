// lindelta's closed-form reachability scaling against TOPP-RA (LP per grid
// point) on the same paths, grids and limits.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "lindelta/trajectory/time_optimal.hpp"
#include "toppra_peer.hpp"

using namespace lindelta;

namespace {

struct Case {
  const char* name;
  std::vector<Vec3> points;
  std::vector<double> blend;
  double payload;
};

std::vector<Case> cases() {
  const double z = -0.98, h = 0.1525;
  return {
      {"standard-half", {{-h, 0, z}, {-h, 0, z + 0.025}, {h, 0, z + 0.025}, {h, 0, z}}, {0, 0.0125, 0.0125, 0}, 0.1},
      {"diagonal-3d", {{0.05, -0.12, -0.92}, {-0.10, 0.08, -0.98}, {0.12, 0.10, -1.02}}, {0, 0.04, 0}, 0.0},
      {"long-line", {{-0.2, 0.1, -0.9}, {0.15, -0.15, -1.05}}, {0, 0}, 0.5},
  };
}

TEST(TimeOptimalVsToppra, SameDurationOnTheSameGrid) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    Robot robot = reference_robot();
    robot.m_load = c.payload;
    const BlendedPath path(c.points, c.blend);
    const MotionLimits lim;
    const std::vector<double> grid = default_grid(path);
    const SpeedProfile mine = solve_time_optimal(torque_problem(robot, path, lim, grid));
    const test::ToppraScaling peer = test::toppra_scaling(robot, path, lim, grid);
    ASSERT_TRUE(peer.ok) << peer.error;
    ASSERT_EQ(peer.s.size(), mine.s.size());
    std::printf("%s: lindelta %.6f s, TOPP-RA %.6f s (%+.3f %%)\n", c.name, mine.duration(), peer.duration,
                100 * (mine.duration() / peer.duration - 1));
    EXPECT_NEAR(mine.duration(), peer.duration, 0.01 * peer.duration);
    double worst = 0, peak = 0;
    for (std::size_t k = 0; k < peer.s.size(); ++k) {
      EXPECT_NEAR(mine.s[k], peer.s[k], 1e-12);
      worst = std::max(worst, std::abs(mine.v[k] - std::sqrt(std::max(0.0, peer.x[k]))));
      peak = std::max(peak, mine.v[k]);
    }
    EXPECT_LT(worst, 0.02 * peak) << "speed profiles differ by " << worst << " m/s";
  }
}

}  // namespace

// TOPP-RA's solver on lindelta's own discretised problem (the solver-only
// comparison of bench/motion): the same rows at the same grid points and the
// same discretisation, so the two solvers must agree to round-off, not 1 %.
TEST(TimeOptimalVsToppra, SolversAgreeOnTheSameConstraintData) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    Robot robot = reference_robot();
    robot.m_load = c.payload;
    const BlendedPath path(c.points, c.blend);
    const ScalingProblem problem = torque_problem(robot, path, MotionLimits{}, default_grid(path));
    const SpeedProfile mine = solve_time_optimal(problem);
    test::ToppraSolver toppra(problem);
    const test::ToppraScaling peer = toppra.solve();
    ASSERT_TRUE(peer.ok) << peer.error;
    ASSERT_EQ(peer.s.size(), mine.s.size());
    std::printf("%s, same constraint data: lindelta %.6f s, TOPP-RA %.6f s (%+.4f %%)\n", c.name, mine.duration(),
                peer.duration, 100 * (mine.duration() / peer.duration - 1));
    EXPECT_NEAR(mine.duration(), peer.duration, 1e-6 * peer.duration);
    double worst = 0, peak = 0;
    for (std::size_t k = 0; k < peer.s.size(); ++k) {
      worst = std::max(worst, std::abs(mine.v[k] - std::sqrt(std::max(0.0, peer.x[k]))));
      peak = std::max(peak, mine.v[k]);
    }
    EXPECT_LT(worst, 1e-4 * peak) << "speed profiles differ by " << worst << " m/s";
    // Solving twice gives the same answer (the benchmark solves one prepared problem many times).
    EXPECT_EQ(toppra.solve().duration, peer.duration);
  }
}
