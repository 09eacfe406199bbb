// The error model's analytic Jacobian against central differences of its own
// residuals, and what the SVD/QR says can be identified: the structure of a
// linear delta's geometry (18 numbers of 30; with a device frame of 36).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "lindelta/calibrate/calibrate.hpp"
#include "lindelta/calibrate/error_model.hpp"
#include "lindelta/calibrate/identifiability.hpp"
#include "lindelta/calibrate/poses.hpp"
#include "lindelta/config/load.hpp"
#include "lindelta/sim/tracker.hpp"
#include "synthetic.hpp"

using namespace lindelta;
using namespace lindelta::calibrate;

namespace {

const Setup& model() {
  static const Setup s = load_setup(std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml");
  return s;
}

std::vector<std::string> names(const std::vector<int>& idx) {
  std::vector<std::string> out;
  for (const int j : idx) out.push_back(param_name(j));
  return out;
}

TEST(ErrorModel, JacobianMatchesCentralDifferences) {
  const Geometry nominal = geometry_of(model());
  test::HiddenMachine m;
  m.geometry = as_built(nominal, {}, 4);
  m.device.R = sim::rpy_matrix(Vec3(0.3, 0.1, -1.0));
  m.device.t = Vec3(0.5, 2.0, -0.4);
  const MeasurementFile f = test::measure(model().robot, nominal, m, workspace_sample(model().robot, 12, 3), 0, 1);
  const ErrorModel em(model().robot, nominal, m.device);
  // Away from θ = 0, so that the normalisation and exp(ω) terms count.
  Eigen::VectorXd th = Eigen::VectorXd::Random(kParams) * 2e-3;
  Eigen::VectorXd r, rp, rm;
  Eigen::MatrixXd J;
  ASSERT_EQ(residuals(em, th, f.rows, r, &J), -1);
  double worst = 0;
  for (int j = 0; j < kParams; ++j) {
    const double h = 1e-7;
    Eigen::VectorXd a = th, b = th;
    a[j] += h;
    b[j] -= h;
    residuals(em, a, f.rows, rp);
    residuals(em, b, f.rows, rm);
    const Eigen::VectorXd fd = (rp - rm) / (2 * h);
    const double err = (fd - J.col(j)).cwiseAbs().maxCoeff() / std::max(1.0, J.col(j).cwiseAbs().maxCoeff());
    EXPECT_LT(err, 1e-6) << param_name(j);
    worst = std::max(worst, err);
  }
  fmt::print("analytic vs central differences, worst relative difference over 36 columns: {:.2e}\n", worst);
}

TEST(ErrorModel, ResidualIsZeroAtTheTruth) {
  const Geometry nominal = geometry_of(model());
  test::HiddenMachine m;
  m.geometry = as_built(nominal, {}, 8);
  const MeasurementFile f = test::measure(model().robot, nominal, m, workspace_sample(model().robot, 10, 2), 0, 1);
  // The truth as a θ: f0, b, l, home are offsets; s through the tangents.
  const ErrorModel em(model().robot, nominal);
  Eigen::VectorXd th = Eigen::VectorXd::Zero(kGeometryParams);
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const int o = kChainParams * i;
    th.segment<3>(o + F0) = m.geometry.f0[k] - nominal.f0[k];
    th.segment<3>(o + B) = m.geometry.b[k] - nominal.b[k];
    th[o + L] = m.geometry.l[i] - nominal.l[i];
    th[o + HOME] = m.geometry.home[i] - nominal.home[i];
    const Vec3& s = m.geometry.s[k];
    th[o + SA] = s.dot(em.u[k]) / s.dot(nominal.s[k]);
    th[o + SB] = s.dot(em.w[k]) / s.dot(nominal.s[k]);
  }
  Eigen::VectorXd r;
  ASSERT_EQ(residuals(em, th, f.rows, r), -1);
  EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-12);
  // And the drawing is millimetres off.
  residuals(em, Eigen::VectorXd::Zero(kGeometryParams), f.rows, r);
  EXPECT_GT(r.cwiseAbs().maxCoeff(), 1e-3);
}

TEST(Identifiability, BaseFrameIdentifies18Of30) {
  const ErrorModel em(model().robot, geometry_of(model()));
  const Eigen::MatrixXd J = design_jacobian(em, design_poses(model(), 40, false).poses, false);
  const Identifiability id = analyse(em, J, false);
  EXPECT_EQ(id.parameters, 30);
  EXPECT_EQ(id.structural_rank, 18);
  EXPECT_EQ(id.rank, 18);
  EXPECT_TRUE(id.not_excited.empty());
  // Alone: every link length and both angles of every rail direction.
  EXPECT_EQ(names(id.alone), (std::vector<std::string>{"s_1a", "s_1b", "l_1", "s_2a", "s_2b", "l_2", "s_3a", "s_3b", "l_3"}));
  // In combination: each f0 with its b and, along the rail, the home offset
  // (c_i = f0_i + home_i s_i − b_i; s_1 = (−0.6157, 0, −0.788)).
  ASSERT_EQ(id.combinations.size(), 9u);
  for (const Combination& c : id.combinations) fmt::print("  {}\n", c.text());
  EXPECT_EQ(id.combinations[0].text(), "f0_1x − 0.6157 home_1 − b_1x");
  EXPECT_EQ(id.combinations[1].text(), "f0_2x + 0.3078 home_2 − b_2x");
  EXPECT_EQ(id.combinations[4].text(), "f0_2y − 0.5332 home_2 − b_2y");
  EXPECT_EQ(id.combinations[6].text(), "f0_1z − 0.788 home_1 − b_1z");
  EXPECT_FALSE(id.frame_with_robot);
  fmt::print("base frame, 40 designed poses: rank {} of {}, condition {:.1f}, σ_min {:.3f}\n", id.rank, id.parameters,
             id.condition, id.sigma_min);
}

TEST(Identifiability, DeviceFrameOnlyWithTheRobotsOwnPose) {
  RigidFrame device;
  device.R = sim::rpy_matrix(Vec3(0.2, 0.1, 1.0));
  device.t = Vec3(1.0, -2.0, 0.5);
  const ErrorModel em(model().robot, geometry_of(model()), device);
  const Eigen::MatrixXd J = design_jacobian(em, design_poses(model(), 40).poses, true);
  const Identifiability id = analyse(em, J, true);
  EXPECT_EQ(id.parameters, 36);
  EXPECT_EQ(id.structural_rank, 18);
  EXPECT_EQ(id.rank, 18);
  EXPECT_TRUE(id.not_excited.empty()) << id.not_excited.front();
  EXPECT_TRUE(id.frame_with_robot);
  EXPECT_EQ(names(id.alone), (std::vector<std::string>{"l_1", "l_2", "l_3"}));
}

TEST(Identifiability, ClusteredPosesMissDirectionsAPlaneIsWorseConditioned) {
  std::vector<Vec3> flat, cluster;
  for (double x = -0.3; x <= 0.3; x += 0.05)
    for (double y = -0.3; y <= 0.3; y += 0.05)
      if (in_workspace(model().robot, Vec3(x, y, -0.95))) flat.emplace_back(x, y, -0.95);
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) cluster.emplace_back(0.01 * a, 0.01 * b, -0.9 + 0.01 * c);
  const ErrorModel em(model().robot, geometry_of(model()));
  const Identifiability designed = analyse(em, design_jacobian(em, design_poses(model(), 40).poses, true), true);
  for (const bool ext : {false, true}) {
    // 27 poses in a 2 cm cube: half the geometry is not seen from there.
    const Identifiability c = analyse(em, design_jacobian(em, cluster, ext), ext);
    fmt::print("27 poses in a 2 cm cube, {}: rank {} of {}\n", ext ? "device frame" : "base frame", c.rank, c.parameters);
    for (const std::string& d : c.not_excited) fmt::print("  not from these poses: {}\n", d);
    EXPECT_LT(c.rank, 12);
    EXPECT_EQ(static_cast<int>(c.not_excited.size()), 18 - c.rank);
    // One height identifies everything, but worse than poses designed for it.
    const Identifiability f = analyse(em, design_jacobian(em, flat, ext), ext);
    fmt::print("{} poses at one height: rank {}, condition {:.1f} (40 designed poses: {:.1f})\n", flat.size(), f.rank,
               f.condition, designed.condition);
    EXPECT_EQ(f.rank, 18);
    EXPECT_GT(f.condition, 3 * designed.condition);
  }
}

}  // namespace
