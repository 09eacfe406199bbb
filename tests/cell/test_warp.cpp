// The override's time warp: the quintic ramp meets its boundary conditions
// and σ is its integral (against a fine trapezoid sum); a ramp started
// mid-ramp keeps s, ṡ and s̈ continuous.
#include <gtest/gtest.h>

#include "lindelta/cell/warp.hpp"

using lindelta::cell::Ramp;
using lindelta::cell::Warp;

TEST(Warp, RampMeetsItsEnds) {
  const Ramp r(1.0, 0.5, 2.0, 0.3, 0.4, -0.7, 0.9);
  EXPECT_NEAR(r.s(1.0), 0.3, 1e-12);
  EXPECT_NEAR(r.ds(1.0 + 1e-9), 0.4, 1e-6);
  EXPECT_NEAR(r.dds(1.0 + 1e-9), -0.7, 1e-5);
  EXPECT_NEAR(r.s(1.5), 0.9, 1e-12);
  EXPECT_NEAR(r.ds(1.5 - 1e-9), 0.0, 1e-6);
  EXPECT_NEAR(r.dds(1.5 - 1e-9), 0.0, 1e-5);
  EXPECT_NEAR(r.s(7.0), 0.9, 1e-12);
  EXPECT_NEAR(r.target(), 0.9, 1e-12);
}

TEST(Warp, SigmaIsTheIntegralOfS) {
  const Ramp r(0.2, 0.4, 1.5, 1.0, 0.0, 0.0, 0.25);
  double sum = 1.5 + r.s(0.0) * 0;  // σ(0.2) = σ0; integrate from 0.2 on
  const int n = 200000;
  const double t0 = 0.2, t1 = 1.0, h = (t1 - t0) / n;
  for (int k = 0; k < n; ++k) sum += 0.5 * h * (r.s(t0 + k * h) + r.s(t0 + (k + 1) * h));
  EXPECT_NEAR(r.sigma(t1), sum, 1e-9);
  EXPECT_NEAR(r.sigma(0.1), 1.5 - 0.1 * 1.0, 1e-12);  // before the ramp: the start value
  // ṡ is the derivative of s (central difference).
  for (double t : {0.25, 0.4, 0.55}) EXPECT_NEAR(r.ds(t), (r.s(t + 1e-6) - r.s(t - 1e-6)) / 2e-6, 1e-6);
}

TEST(Warp, ANewRampMidRampIsSmooth) {
  Warp w(1.0);
  w.ramp_to(0.0, 0.0, 0.5);
  const double t = 0.2;
  const double s = w.s(t), ds = w.ds(t), sigma = w.sigma(t);
  w.ramp_to(t, 1.0, 0.5);
  EXPECT_NEAR(w.s(t + 1e-9), s, 1e-8);
  EXPECT_NEAR(w.ds(t + 1e-9), ds, 1e-6);
  EXPECT_NEAR(w.sigma(t), sigma, 1e-12);
  EXPECT_NEAR(w.s(t - 0.1), 1.0 - (1.0 - Ramp(0.0, 0.5, 0, 1, 0, 0, 0).s(t - 0.1)), 1e-12);  // the earlier ramp still answers
  EXPECT_NEAR(w.s(t + 0.5), 1.0, 1e-12);
  EXPECT_FALSE(w.ramping(t + 0.5));
}
