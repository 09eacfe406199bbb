#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "lindelta/canopen/units.hpp"

using lindelta::canopen::AxisScaling;

TEST(Units, MetresToCountsWithPolarityAndHomeOffset) {
  AxisScaling s{131072, 0.02, 1, 0.1, 1.27};
  // One pulley revolution = 2π r of belt = one motor revolution of counts.
  EXPECT_EQ(s.to_counts(0.1 + 2 * std::numbers::pi * 0.02), 131072);
  EXPECT_EQ(s.to_counts(0.1), 0);
  EXPECT_NEAR(s.to_metres(s.to_counts(0.1234)), 0.1234, 1.0 / s.counts_per_metre());
  AxisScaling r = s;
  r.polarity = -1;
  EXPECT_EQ(r.to_counts(0.1 + 2 * std::numbers::pi * 0.02), -131072);
  EXPECT_NEAR(r.to_metres(r.to_counts(0.05)), 0.05, 1.0 / r.counts_per_metre());
  EXPECT_NEAR(r.to_metres_per_s(-131072), 2 * std::numbers::pi * 0.02, 1e-12);
}

TEST(Units, TorquePerMilleOfRated) {
  AxisScaling s{131072, 0.02, 1, 0, 1.27};
  EXPECT_EQ(s.to_permille(1.27), 1000);
  EXPECT_EQ(s.to_permille(-0.635), -500);
  EXPECT_NEAR(s.to_nm(250), 0.3175, 1e-12);
  s.polarity = -1;
  EXPECT_EQ(s.to_permille(1.27), -1000);
  EXPECT_NEAR(s.to_nm(-1000), 1.27, 1e-12);
}

TEST(Units, SaturatesInsteadOfOverflowing) {
  AxisScaling s{131072, 0.02, 1, 0, 1.27};
  EXPECT_EQ(s.to_counts(1e9), 2147483647);
  EXPECT_EQ(s.to_counts(-1e9), -2147483647 - 1);
  EXPECT_EQ(s.to_counts(std::nan("")), 0);
  EXPECT_EQ(s.to_permille(1e6), 32767);
}
