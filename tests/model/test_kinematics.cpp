// Kinematics against finite differences of the closed-form IK and against FK.
#include <gtest/gtest.h>

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"
#include "support/model_checks.hpp"
#include "paths.hpp"

using namespace lindelta;

namespace {

Vec3 ik(const Robot& robot, const Vec3& P) {
  Data data;
  EXPECT_EQ(inverse_kinematics(robot, data, P), Status::Ok);
  return data.d;
}

class AlongPath : public ::testing::TestWithParam<std::string_view> {};

// ḋ = J ẋ and d̈ = J ẍ + u against central differences of d(t) = IK(P(t)).
TEST_P(AlongPath, SliderVelocityAndAccelerationMatchFiniteDifferences) {
  const SpiralPath path = *paper_trajectory(GetParam());
  const Robot robot = test::robot_for(path);
  Data data;
  double worst_v = 0, worst_a = 0, peak_u = 0;
  for (double t = 0.05; t < path.duration() - 0.05; t += 0.0375) {
    const TrajectoryPoint pt = sample(path, t);
    ASSERT_EQ(kinematics(robot, data, pt.p, pt.v, pt.a), Status::Ok) << "t=" << t;
    const double hv = 1e-5, ha = 1e-4;
    const Vec3 v_fd = (ik(robot, sample(path, t + hv).p) - ik(robot, sample(path, t - hv).p)) / (2 * hv);
    const Vec3 a_fd = (ik(robot, sample(path, t + ha).p) - 2 * ik(robot, pt.p) +
                       ik(robot, sample(path, t - ha).p)) / (ha * ha);
    worst_v = std::max(worst_v, (data.d_dot - v_fd).cwiseAbs().maxCoeff());
    worst_a = std::max(worst_a, (data.d_ddot - a_fd).cwiseAbs().maxCoeff());
    peak_u = std::max(peak_u, data.u.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_v, 1e-7);  // m/s; truncation error of the difference is ~1e-9
  EXPECT_LT(worst_a, 1e-4);  // m/s²; truncation ~1e-6, while u itself is ~0.1–1 m/s²
  EXPECT_GT(peak_u, 1e-2);   // the centripetal term matters here: dropping it would fail above
}

// ω_i against ė_i = ω_i × e_i, and ω̇_i against the difference of ω_i.
TEST_P(AlongPath, LinkAngularVelocityAndAccelerationMatchFiniteDifferences) {
  const SpiralPath path = *paper_trajectory(GetParam());
  const Robot robot = test::robot_for(path);
  Data data, ahead, behind;
  const double h = 1e-5;
  double worst_w = 0, worst_wd = 0;
  for (double t = 0.05; t < path.duration() - 0.05; t += 0.05) {
    const TrajectoryPoint pt = sample(path, t), pa = sample(path, t + h), pb = sample(path, t - h);
    ASSERT_EQ(kinematics(robot, data, pt.p, pt.v, pt.a), Status::Ok);
    ASSERT_EQ(kinematics(robot, ahead, pa.p, pa.v, pa.a), Status::Ok);
    ASSERT_EQ(kinematics(robot, behind, pb.p, pb.v, pb.a), Status::Ok);
    for (int i = 0; i < 3; ++i) {
      const Vec3 e_dot = (ahead.e[i] - behind.e[i]) / (2 * h);
      worst_w = std::max(worst_w, (e_dot - data.w[i].cross(data.e[i])).norm());
      EXPECT_NEAR(data.w[i].dot(data.e[i]), 0.0, 1e-14);  // rods do not spin
      const Vec3 w_dot = (ahead.w[i] - behind.w[i]) / (2 * h);
      worst_wd = std::max(worst_wd, (w_dot - data.wd[i]).norm());
    }
  }
  EXPECT_LT(worst_w, 1e-7);
  EXPECT_LT(worst_wd, 1e-5);
}

// The paper's link Jacobians (docs/model.md §4.2), J_vi = (E3 + s_i J_i)/2 and
// J_ωi = skew(e_i)(E3 − s_i J_i)/l_i, reproduce v_ci = (ẋ + ḋ_i s_i)/2 and ω_i.
TEST_P(AlongPath, LinkJacobiansMapPlatformVelocity) {
  const SpiralPath path = *paper_trajectory(GetParam());
  const Robot robot = test::robot_for(path);
  Data data;
  for (double t = 0.0; t <= path.duration(); t += 0.25) {
    const TrajectoryPoint pt = sample(path, t);
    ASSERT_EQ(kinematics(robot, data, pt.p, pt.v, pt.a), Status::Ok);
    for (int i = 0; i < 3; ++i) {
      const Vec3& s = robot.chain[i].s;
      const Mat3 sJ = s * data.J.row(i);
      Mat3 skew_e;
      skew_e << 0, -data.e[i].z(), data.e[i].y(), data.e[i].z(), 0, -data.e[i].x(), -data.e[i].y(), data.e[i].x(), 0;
      const Mat3 Jv = 0.5 * (Mat3::Identity() + sJ), Jw = skew_e * (Mat3::Identity() - sJ) / robot.chain[i].l;
      const Vec3 v_c = 0.5 * (pt.v + data.d_dot[i] * s);
      EXPECT_LT((Jv * pt.v - v_c).norm(), 1e-14);
      EXPECT_LT((Jw * pt.v - data.w[i]).norm(), 1e-13);
    }
    EXPECT_LT((data.J * data.Jinv - Mat3::Identity()).norm(), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(PaperPaths, AlongPath, ::testing::ValuesIn(test::kPaths),
                         [](const auto& info) {
                           std::string n(info.param);
                           for (char& c : n) if (c == '-') c = '_';
                           return n;
                         });

TEST(ForwardKinematics, InvertsInverseKinematicsOverTheWorkspace) {
  const test::RoundTrip r = test::fk_round_trip(reference_robot(), Vec3(-0.25, -0.25, -1.10), Vec3(0.25, 0.25, -0.70), 0.05);
  EXPECT_TRUE(r.ok);
  EXPECT_GT(r.points, 500);  // the grid really covers the workspace
  EXPECT_LT(r.worst, 1e-12);
}

TEST(ForwardKinematics, RejectsSliderPositionsNoPoseSatisfies) {
  // Within the reference rails every triple is assemblable; on longer rails it is not.
  Robot robot = reference_robot();
  for (auto& ch : robot.chain) ch.d_max = 3.0;
  Data data;
  // One slider high, two far down their rails: the three links cannot meet.
  EXPECT_EQ(forward_kinematics(robot, data, Vec3(0.30, 2.0, 2.0)), Status::Inconsistent);
  // A consistent triple, then one slider pushed 1 m further: inconsistent.
  ASSERT_EQ(inverse_kinematics(robot, data, Vec3(0, 0, -0.9)), Status::Ok);
  Vec3 d = data.d;
  d[1] += 1.0;
  EXPECT_EQ(forward_kinematics(robot, data, d), Status::Inconsistent);
  d = Vec3(0.5, std::numeric_limits<double>::quiet_NaN(), 0.5);
  EXPECT_EQ(forward_kinematics(robot, data, d), Status::NonFinite);
}

TEST(ForwardKinematics, ReportsSliderOutsideTravel) {
  const Robot robot = reference_robot();
  Data data;
  ASSERT_EQ(inverse_kinematics(robot, data, Vec3(0, 0, -0.6)), Status::OutOfTravel);
  const Vec3 d = data.d;  // all three above d_min = 0.30
  EXPECT_EQ(forward_kinematics(robot, data, d), Status::OutOfTravel);
  EXPECT_NEAR(data.P.z(), -0.6, 1e-12);  // the pose is still computed
}

}  // namespace
