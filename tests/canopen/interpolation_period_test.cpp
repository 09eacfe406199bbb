#include <gtest/gtest.h>

#include <limits>

#include "lindelta/canopen/interpolation_period.hpp"

using lindelta::canopen::interpolation_period;
using lindelta::canopen::InterpolationPeriod;

TEST(InterpolationPeriod, CoarsestExactUnit) {
  EXPECT_EQ(interpolation_period(1e-3), (InterpolationPeriod{1, -3}));
  EXPECT_EQ(interpolation_period(2e-3), (InterpolationPeriod{2, -3}));
  EXPECT_EQ(interpolation_period(2.5e-3), (InterpolationPeriod{25, -4}));
  EXPECT_EQ(interpolation_period(0.5e-3), (InterpolationPeriod{5, -4}));
  EXPECT_EQ(interpolation_period(250e-6), (InterpolationPeriod{25, -5}));
  EXPECT_EQ(interpolation_period(0.1), (InterpolationPeriod{1, -1}));
  EXPECT_EQ(interpolation_period(4.0), (InterpolationPeriod{4, 0}));
  EXPECT_EQ(interpolation_period(1.0 / 1000.0 * 3.0), (InterpolationPeriod{3, -3}));  // 0.003 not exact in binary
  for (double p : {1e-3, 2.5e-3, 125e-6, 0.02, 7e-6})
    EXPECT_NEAR(interpolation_period(p)->seconds(), p, 1e-12 * p) << p;
}

TEST(InterpolationPeriod, NoneWhenNotAWhole1To255) {
  EXPECT_FALSE(interpolation_period(1.0 / 3000.0));  // 333.33 µs
  EXPECT_FALSE(interpolation_period(256.0));
  EXPECT_FALSE(interpolation_period(0.0));
  EXPECT_FALSE(interpolation_period(-1e-3));
  EXPECT_FALSE(interpolation_period(1e-7));  // finer than 10^-6 s
  EXPECT_FALSE(interpolation_period(std::numeric_limits<double>::quiet_NaN()));
}

TEST(InterpolationPeriod, InTheDrivesFixedUnit) {
  EXPECT_EQ(interpolation_period(2e-3, -3), (InterpolationPeriod{2, -3}));
  EXPECT_EQ(interpolation_period(2e-3, -4), (InterpolationPeriod{20, -4}));
  EXPECT_EQ(interpolation_period(1e-3, -6), std::nullopt);  // 1000 µs > 255
  EXPECT_EQ(interpolation_period(2.5e-3, -3), std::nullopt);
  EXPECT_EQ(interpolation_period(250e-6, -6), (InterpolationPeriod{250, -6}));
}
