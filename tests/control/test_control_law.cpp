// The control laws: exact model torque on the reference, linear error response.
#include <gtest/gtest.h>

#include <cmath>

#include "lindelta/control/control_law.hpp"
#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"

using namespace lindelta;

namespace {

TorqueSample reference_at(const Robot& robot, double t) {
  Data data;
  TorqueSample s;
  EXPECT_EQ(evaluate(robot, data, sample(*paper_trajectory("spiral"), t), s), Status::Ok);
  return s;
}

TEST(ComputedTorque, OnTheReferenceItIsTheModelTorque) {
  const Robot robot = reference_robot();
  Data data;
  const ControlGains gains;
  for (double t = 0; t < 2.0; t += 0.13) {
    const TorqueSample ref = reference_at(robot, t);
    Vec3 tau;
    ASSERT_EQ(computed_torque(robot, data, ref, ref.d, ref.d_dot, gains, Vec3::Constant(10), tau), Status::Ok);
    EXPECT_LT((tau - ref.tau).norm(), 1e-12);
  }
}

TEST(ComputedTorque, ErrorResponseIsMTimesTheGains) {
  const Robot robot = reference_robot();
  Data data, at_d;
  ControlGains gains;
  gains.kp = Vec3(2500, 3000, 3500);
  gains.kd = Vec3(100, 110, 120);
  const TorqueSample ref = reference_at(robot, 0.8);
  const Vec3 e(1e-4, -2e-4, 5e-5), edot(1e-3, 2e-3, -1e-3);
  const Vec3 d = ref.d - e, dd = ref.d_dot - edot;  // the robot lags the reference
  Vec3 tau;
  ASSERT_EQ(computed_torque(robot, data, ref, d, dd, gains, Vec3::Constant(10), tau), Status::Ok);
  ASSERT_EQ(joint_state(robot, at_d, d, dd), Status::Ok);
  joint_terms(robot, at_d);
  const Vec3 expected = at_d.M * (ref.d_ddot + gains.kd.cwiseProduct(edot) + gains.kp.cwiseProduct(e)) + at_d.c + at_d.G;
  EXPECT_LT((tau - expected).norm(), 1e-12);
  EXPECT_GT((tau - ref.tau).norm(), 0.05);  // and the correction is not negligible
}

TEST(ComputedTorque, ClampsAndReportsBadMeasurements) {
  const Robot robot = reference_robot();
  Data data;
  const TorqueSample ref = reference_at(robot, 0.5);
  Vec3 tau;
  bool clamped = false;
  ASSERT_EQ(computed_torque(robot, data, ref, ref.d - Vec3::Constant(0.05), ref.d_dot, ControlGains{},
                            Vec3::Constant(0.5), tau, &clamped), Status::Ok);
  EXPECT_TRUE(clamped);
  EXPECT_LE(tau.cwiseAbs().maxCoeff(), 0.5);
  const Vec3 nan = Vec3::Constant(std::nan(""));
  EXPECT_EQ(computed_torque(robot, data, ref, nan, ref.d_dot, ControlGains{}, Vec3::Constant(1), tau),
            Status::NonFinite);
  EXPECT_EQ(tau, Vec3::Zero());
  Robot long_rails = robot;
  for (auto& ch : long_rails.chain) ch.d_max = 3;
  EXPECT_EQ(computed_torque(long_rails, data, ref, Vec3(0.3, 2.0, 2.0), ref.d_dot, ControlGains{},
                            Vec3::Constant(1), tau), Status::Inconsistent);
  EXPECT_EQ(tau, Vec3::Zero());
}

TEST(CspFeedforward, IsTheClampedModelTorque) {
  const TorqueSample ref = reference_at(reference_robot(), 0.3);
  bool clamped = true;
  EXPECT_EQ(csp_feedforward(ref, Vec3::Constant(10), &clamped), ref.tau);
  EXPECT_FALSE(clamped);
  const Vec3 c = csp_feedforward(ref, Vec3::Constant(0.1), &clamped);
  EXPECT_TRUE(clamped);
  EXPECT_LE(c.cwiseAbs().maxCoeff(), 0.1);
}

TEST(VelocityEstimator, TracksARampWithoutLagAndASineClosely) {
  const double dt = 1e-3;
  VelocityEstimator est(dt, 50.0);
  const Vec3 v(0.3, -0.2, 0.1);
  est.reset(Vec3::Zero());
  for (int k = 1; k <= 500; ++k) est.update(v * (k * dt));
  EXPECT_LT((est.velocity() - v).norm(), 1e-9);  // type-2 tracker: no steady-state error
  VelocityEstimator sine(dt, 50.0);
  const double w = 2 * M_PI * 2.0;  // 2 Hz, as fast as the paper's sweeps
  sine.reset(Vec3::Zero(), Vec3::Constant(0.1 * w));
  double worst = 0;
  for (int k = 1; k <= 2000; ++k) {
    const double t = k * dt;
    sine.update(Vec3::Constant(0.1 * std::sin(w * t)));
    if (k > 200) worst = std::max(worst, std::abs(sine.velocity()[0] - 0.1 * w * std::cos(w * t)));
  }
  EXPECT_LT(worst, 0.02 * 0.1 * w);  // within 2 % of the amplitude
}

TEST(VelocityEstimator, StaysStableForAnyRequestedBandwidth) {
  for (double bw : {10.0, 50.0, 100.0, 500.0, 5000.0}) {
    VelocityEstimator est(1e-3, bw);
    est.reset(Vec3::Zero());
    for (int k = 1; k <= 5000; ++k) est.update(Vec3::Constant(0.2 * k * 1e-3 + (k % 2 ? 1e-6 : -1e-6)));
    EXPECT_TRUE(est.velocity().allFinite()) << bw;
    EXPECT_NEAR(est.velocity()[0], 0.2, 0.01) << "bandwidth " << bw;
  }
}

}  // namespace
