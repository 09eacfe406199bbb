// base_parameters on regressors with known structure: the 16 parameters of a
// good excitation are all identifiable alone; adding columns that the physics
// ties together (the payload beside the platform, a torque-sensor offset per
// axis) is found and written as the combinations the equations predict.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "lindelta/config/load.hpp"
#include "lindelta/identify/base_parameters.hpp"
#include "lindelta/identify/excitation.hpp"
#include "lindelta/identify/identify.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/model/regressor.hpp"

using namespace lindelta;
using namespace lindelta::identify;

namespace {

struct Stacked {
  Eigen::MatrixXd W;  // 16 columns of the regressor, then the extra ones
  Eigen::VectorXd scale;
  std::vector<std::string> names;
};

// The regressor along a designed excitation, with a payload column (the same
// point mass as the platform) and one torque offset column per axis.
Stacked stacked(bool extra) {
  const lindelta::Setup s = load_setup(std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml");
  ExcitationOptions o;
  o.evaluations = 800;
  o.duration = 3.0;
  const FourierTrajectory f =
      design_excitation(s.robot, s.config.limits, s.config.limits.max_torque, 1000.0, o).trajectory;
  const int n = kNumDynParams + (extra ? 4 : 0);
  Stacked st;
  st.W.resize(0, n);
  Data data;
  Regressor Y;
  for (double t = 0; t < f.duration(); t += 0.01) {
    const TrajectoryPoint pt = f.sample(t);
    EXPECT_EQ(kinematics(s.robot, data, pt.p, pt.v, pt.a), Status::Ok);
    regressor(s.robot, data, Y);
    st.W.conservativeResize(st.W.rows() + 3, n);
    st.W.bottomRows(3).leftCols(kNumDynParams) = Y;
    if (extra) {
      st.W.bottomRows(3).col(kNumDynParams) = Y.col(0);                   // payload
      st.W.bottomRows(3).rightCols(3) = Eigen::Matrix3d::Identity();      // offsets
    }
  }
  st.scale.resize(n);
  st.scale.head(kNumDynParams) = prior_scale(s.robot);
  st.names = estimate_names();
  if (extra) {
    st.scale.tail(4) << 0.1, 0.01, 0.01, 0.01;
    for (const char* x : {"m_load", "o_1", "o_2", "o_3"}) st.names.emplace_back(x);
  }
  return st;
}

}  // namespace

TEST(BaseParameters, AllSixteenAloneOnAnExcitation) {
  const Stacked st = stacked(false);
  const BaseParameters b = base_parameters(st.W, st.scale);
  EXPECT_EQ(b.rank, kNumDynParams);
  EXPECT_EQ(b.alone.size(), static_cast<std::size_t>(kNumDynParams));
  EXPECT_TRUE(b.combinations.empty());
  EXPECT_LT(b.condition, 2000);
}

TEST(BaseParameters, FindsWhatThePhysicsTiesTogether) {
  const Stacked st = stacked(true);
  const BaseParameters b = base_parameters(st.W, st.scale);
  // Payload = platform (one column twice); per axis the slider's column is
  // r² × the rotor's (d̈ part) minus r g·s × the offset's (its weight): 4 ties.
  EXPECT_EQ(b.rank, kNumDynParams + 4 - 4);
  std::vector<std::string> not_alone;
  for (int j : b.not_alone) not_alone.push_back(st.names[static_cast<std::size_t>(j)]);
  EXPECT_EQ(not_alone, (std::vector<std::string>{"m_p", "m_s1", "m_s2", "m_s3", "J_m1", "J_m2", "J_m3", "m_load",
                                                  "o_1", "o_2", "o_3"}));
  // The link masses, friction stay identifiable alone.
  for (const char* alone : {"m_l1", "m_l2", "m_l3", "F_c1", "F_v3"}) {
    bool found = false;
    for (int j : b.alone) found = found || st.names[static_cast<std::size_t>(j)] == alone;
    EXPECT_TRUE(found) << alone;
  }
  // m_p + m_load; and per axis the slider, rotor and offset among themselves
  // only (one dependent per axis, written on the two independent ones: 1 + 3·2).
  ASSERT_EQ(b.combinations.size(), 7u);
  const auto axis_of = [&](int j) { const std::string& n = st.names[static_cast<std::size_t>(j)]; return n.back(); };
  int payload_ties = 0;
  for (const BaseCombination& c : b.combinations) {
    const std::string base = st.names[static_cast<std::size_t>(c.base)];
    SCOPED_TRACE(format_combination(c, st.names));
    if (base == "m_p" || base == "m_load") {
      ++payload_ties;
      ASSERT_EQ(c.dependent.size(), 1u);
      EXPECT_NEAR(c.dependent[0].second, 1.0, 1e-9);
    } else {
      for (const auto& dep : c.dependent) EXPECT_EQ(axis_of(dep.first), base.back());
    }
  }
  EXPECT_EQ(payload_ties, 1);
}
