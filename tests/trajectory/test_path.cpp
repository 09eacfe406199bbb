// The geometric path: exact derivatives, continuity where pieces meet, the
// blend within its radius, lines through the points, bad input refused.
#include <gtest/gtest.h>

#include "lindelta/trajectory/speed_profile.hpp"
#include "paths.hpp"

using namespace lindelta;

namespace {

TEST(BlendedPath, DerivativesAreThoseOfThePositionByFiniteDifferences) {
  for (const auto& path : {test::standard_half(), test::diagonal_3d()}) {
    const double h = 1e-6;
    for (double s = h; s < path->length() - h; s += path->length() / 997) {
      const PathPoint a = path->eval(s - h), b = path->eval(s + h), c = path->eval(s);
      EXPECT_LT(((b.p - a.p) / (2 * h) - c.dp).norm(), 1e-7) << "s = " << s;
      EXPECT_LT(((b.dp - a.dp) / (2 * h) - c.ddp).norm(), 1e-4 * std::max(1.0, c.ddp.norm())) << "s = " << s;
      if (path->piece(s - h) != path->piece(s + h)) continue;  // P''' jumps where pieces meet
      EXPECT_LT(((b.ddp - a.ddp) / (2 * h) - c.dddp).norm(), 1e-4 * std::max(1.0, c.dddp.norm())) << "s = " << s;
    }
  }
}

TEST(BlendedPath, PositionSlopeCurvatureAndItsRateAreContinuousWherePiecesMeet) {
  for (const auto& path : {test::standard_half(), test::diagonal_3d()}) {
    const std::vector<double> b = path->breaks();
    ASSERT_GT(b.size(), 3u);
    for (std::size_t i = 1; i < b.size(); ++i) {
      const PathPoint l = path->eval(b[i] - 1e-10), r = path->eval(b[i]);
      EXPECT_LT((l.p - r.p).norm(), 1e-9);
      EXPECT_LT((l.dp - r.dp).norm(), 1e-7);
      EXPECT_LT((l.ddp - r.ddp).norm(), 1e-4);
      EXPECT_LT(r.ddp.norm(), 1e-6) << "a blend meets its line with zero curvature";
      // ... and zero P''' on both sides: passed at constant speed, the jerk rises from zero.
      EXPECT_LT(l.dddp.norm(), 0.05);  // of ~2e4 m⁻² inside a 12.5 mm blend
      EXPECT_LT(r.dddp.norm(), 0.05);
    }
  }
}

TEST(BlendedPath, LinesThroughThePointsBlendsWithinTheirRadius) {
  const auto path = test::standard_half();
  const double z = -0.98, h = 0.1525, lift = 0.025;
  EXPECT_LT((path->eval(0).p - Vec3(-h, 0, z)).norm(), 1e-15);
  EXPECT_LT((path->eval(path->length()).p - Vec3(h, 0, z)).norm(), 1e-12);
  EXPECT_LT((path->eval(0.005).p - Vec3(-h, 0, z + 0.005)).norm(), 1e-15);  // still on the vertical line
  // Arc length on the lines: |P'| = 1 there, and close to 1 in the blends.
  double lo = 1e9, hi = 0, closest = 1e9;
  const Vec3 corner(-h, 0, z + lift);
  for (double s = 0; s <= path->length(); s += 1e-4) {
    const PathPoint p = path->eval(s);
    lo = std::min(lo, p.dp.norm());
    hi = std::max(hi, p.dp.norm());
    closest = std::min(closest, (p.p - corner).norm());
  }
  EXPECT_GT(lo, 0.9);
  EXPECT_LT(hi, 1.1);
  EXPECT_GT(closest, 0.001);   // rounded off ...
  EXPECT_LT(closest, 0.0125);  // ... within the blend radius
  // Straight length 12.5 + 280 + 12.5 mm plus two blends of about 20 mm each.
  EXPECT_GT(path->length(), 0.305 + 0.025);
  EXPECT_LT(path->length(), 0.355);
  EXPECT_EQ(path->leg(0.001), 0);
  EXPECT_EQ(path->leg(0.1), 1);
  EXPECT_EQ(path->leg(path->length()), 2);
}

TEST(BlendedPath, RefusesWhatIsNotAPath) {
  EXPECT_THROW(BlendedPath({{0, 0, -0.9}}, {0}), std::invalid_argument);
  EXPECT_THROW(BlendedPath({{0, 0, -0.9}, {0, 0, -0.9}}, {0, 0}), std::invalid_argument);
  // A corner without a blend is a stop, not a path.
  EXPECT_THROW(BlendedPath({{0, 0, -0.9}, {0.1, 0, -0.9}, {0.1, 0.1, -0.9}}, {0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(BlendedPath({{0, 0, -0.9}, {0.1, 0, -0.9}, {0, 0, -0.9}}, {0, 0.01, 0}), std::invalid_argument);
  EXPECT_NO_THROW(BlendedPath({{0, 0, -0.9}, {0.1, 0, -0.9}, {0.2, 0, -0.9}}, {0, 0, 0}));  // collinear
}

TEST(SpeedProfile, PiecewiseCubicIsContinuousAndRestsOutsideItsSpan) {
  SpeedProfile p;
  p.push(0.0, 0.0, 0.0, 0.0, 100.0);
  p.push(0.1, 100.0 * 1e-3 / 6, 100.0 * 0.01 / 2, 10.0, -100.0);
  p.push(0.2, 0.0, 0.0, 0.0, 0.0);  // s is what the pieces imply; set below
  const PathState end = p.at(0.2 - 1e-12);
  p.s.back() = end.s;
  p.v.back() = 0;
  EXPECT_NEAR(end.v, 1.0, 1e-9);  // 0.5 + 0.5
  const PathState mid_l = p.at(0.1 - 1e-12), mid_r = p.at(0.1);
  EXPECT_NEAR(mid_l.s, mid_r.s, 1e-12);
  EXPECT_NEAR(mid_l.v, mid_r.v, 1e-9);
  EXPECT_NEAR(mid_l.a, mid_r.a, 1e-9);
  EXPECT_EQ(p.at(-1).v, 0.0);
  EXPECT_EQ(p.at(5).s, p.s.back());
  EXPECT_EQ(p.at(5).a, 0.0);
}

}  // namespace
