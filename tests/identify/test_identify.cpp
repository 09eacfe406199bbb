// fit() on logs of a hidden machine made from its model (no drives):
// recovery of every parameter, the weights, the payload-only fit, and the
// refusals: runs that do not excite, too short, bad positions.
#include <gtest/gtest.h>

#include "lindelta/config/load.hpp"
#include "lindelta/control/motion_check.hpp"
#include "lindelta/identify/error.hpp"
#include "lindelta/identify/excitation.hpp"
#include "lindelta/identify/identify.hpp"
#include "lindelta/trajectory/paper_trajectory.hpp"
#include "synthetic_log.hpp"

using namespace lindelta;
using namespace lindelta::identify;

namespace {

const Setup& setup() {
  static const Setup s = load_setup(std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml");
  return s;
}

const FourierTrajectory& excitation() {
  static const FourierTrajectory f = [] {
    ExcitationOptions o;
    o.evaluations = 1500;
    const Vec3 tau_max = setup().config.limits.max_torque;
    return design_excitation(setup().robot, setup().config.limits, tau_max, 1000.0, o).trajectory;
  }();
  return f;
}

void expect_recovered(const Identification& id, const Robot& truth, double mass_tol, double friction_tol,
                      bool noisy = true) {
  DynParams t = dyn_params(truth);
  t[0] = truth.m_p;
  for (const Estimate& e : id.estimates) {
    const double rel = std::abs(e.value - t[e.index]) / t[e.index];
    const double tol = e.index < DynParamIndex::coulomb ? mass_tol : friction_tol;
    EXPECT_LT(rel, tol) << e.name << ": identified " << e.value << ", true " << t[e.index] << " (σ " << e.stddev << ")";
    EXPECT_FALSE(e.at_bound) << e.name;
    // The reported uncertainty is honest: the error within a few σ.
    if (noisy) {
      EXPECT_LT(std::abs(e.value - t[e.index]), 4 * e.stddev) << e.name;
    }
  }
}

}  // namespace

TEST(Identify, RecoversTheHiddenMachineWithoutNoise) {
  const Robot truth = test::hidden_machine(setup().robot);
  const Identification id = fit(setup().robot, {test::synthetic_log(truth, excitation(), 0.0, 1)}, {});
  EXPECT_EQ(id.base.rank, kNumDynParams);
  EXPECT_LT(id.base.condition, 1000);
  expect_recovered(id, truth, 1e-2, 5e-2, false);  // quantised positions, no noise
  for (int i = 0; i < 3; ++i) EXPECT_LT(id.rms_identified[i], 0.05 * id.rms_model[i]);
}

TEST(Identify, RecoversTheHiddenMachineAtFiveMilliNewtonMetresNoise) {
  const Robot truth = test::hidden_machine(setup().robot);
  const Identification id = fit(setup().robot, {test::synthetic_log(truth, excitation(), 0.005, 2)}, {});
  expect_recovered(id, truth, 0.02, 0.10);
  // Filtering at 20 Hz leaves about √(2·20/1000) of the white noise.
  for (int i = 0; i < 3; ++i) EXPECT_LT(id.rms_identified[i], 0.005 * 0.4);
}

TEST(Identify, AtTwentyMilliNewtonMetresTheStandardDeviationsGrowHonestly) {
  // Four times the noise: each σ about four times larger, the errors still within 4 σ,
  // the strongly excited masses and rotor inertias still within 2 %.
  const Robot truth = test::hidden_machine(setup().robot);
  const Identification lo = fit(setup().robot, {test::synthetic_log(truth, excitation(), 0.005, 12)}, {});
  const Identification hi = fit(setup().robot, {test::synthetic_log(truth, excitation(), 0.02, 12)}, {});
  DynParams t = dyn_params(truth);
  t[0] = truth.m_p;
  for (std::size_t k = 0; k < hi.estimates.size(); ++k) {
    const Estimate& e = hi.estimates[k];
    EXPECT_NEAR(e.stddev / lo.estimates[k].stddev, 4.0, 0.8) << e.name;
    EXPECT_LT(std::abs(e.value - t[e.index]), 4 * e.stddev) << e.name;
    if (e.index < DynParamIndex::link || (e.index >= DynParamIndex::rotor && e.index < DynParamIndex::coulomb)) {
      EXPECT_LT(std::abs(e.value - t[e.index]), 0.02 * t[e.index]) << e.name;
    }
  }
}

TEST(Identify, PayloadOnly) {
  Robot truth = setup().robot;
  truth.m_load = 0.237;  // a new gripper the model does not know yet
  IdentifyOptions opt;
  opt.payload_only = true;
  FourierTrajectory shortrun = excitation();
  shortrun.T = 4.0;
  const Identification id = fit(setup().robot, {test::synthetic_log(truth, shortrun, 0.01, 3)}, opt);
  ASSERT_EQ(id.estimates.size(), 1u);
  EXPECT_EQ(id.estimates[0].name, "payload");
  EXPECT_NEAR(id.estimates[0].value, 0.237, 0.003);
  EXPECT_NEAR(id.robot.m_load, id.estimates[0].value, 1e-15);
  EXPECT_EQ(id.robot.m_p, setup().robot.m_p);
}

TEST(Identify, KnownPayloadOfEachRunIsTakenOut) {
  // Two runs carrying different payloads still give one platform mass.
  const Robot truth = test::hidden_machine(setup().robot);
  Robot loaded = truth;
  loaded.m_load = 0.1;
  RunLog a = test::synthetic_log(truth, excitation(), 0.0, 4), b = test::synthetic_log(loaded, excitation(), 0.0, 5);
  a.payload = 0.0;
  b.payload = 0.1;
  const Identification id = fit(setup().robot, {a, b}, {});
  EXPECT_NEAR(id.estimates[0].value, truth.m_p, 2e-3 * truth.m_p);
  EXPECT_EQ(id.run_payloads, (std::vector<double>{0.0, 0.1}));
}

TEST(Identify, AHoldDoesNotExcite) {
  // The robot held still: only gravity, so rotor inertias and friction are unseen.
  RunLog hold = test::synthetic_log(setup().robot, excitation(), 0.005, 6);
  for (auto& r : hold.rows) r.d = hold.rows.front().d;
  try {
    fit(setup().robot, {hold}, {});
    FAIL() << "a hold was identified";
  } catch (const IdentifyError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("regressor rank "), std::string::npos) << what;
    EXPECT_NE(what.find(" of 16: the run does not excite "), std::string::npos) << what;
    EXPECT_NE(what.find("J_m1"), std::string::npos) << what;
    EXPECT_NE(what.find("F_v3"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line";
  }
}

TEST(Identify, AMoveAlongOneLineDoesNotExciteEverything) {
  // Load-x moves the platform along x only: is it enough for all 16? It must
  // either identify them or say which it cannot, never return a silent guess.
  SpiralPath p = *paper_trajectory("load-x");
  p.load = 0;
  p.rho_x = 0.0;  // the platform stands still: only gravity again
  try {
    fit(setup().robot, {test::synthetic_log(setup().robot, p, 0.005, 7)}, {});
    FAIL() << "a standing platform was identified";
  } catch (const IdentifyError& e) {
    EXPECT_NE(std::string(e.what()).find("regressor rank"), std::string::npos) << e.what();
  }
}

TEST(Identify, TooFewSamples) {
  RunLog log = test::synthetic_log(setup().robot, excitation(), 0.005, 8);
  log.rows.resize(30);
  try {
    fit(setup().robot, {log}, {});
    FAIL();
  } catch (const IdentifyError& e) {
    EXPECT_NE(std::string(e.what()).find("too few samples"), std::string::npos) << e.what();
  }
  log.rows.resize(400);  // long enough for the filter, not for 16 parameters
  try {
    fit(setup().robot, {log}, {});
    FAIL();
  } catch (const IdentifyError& e) {
    EXPECT_NE(std::string(e.what()).find("too few samples"), std::string::npos) << e.what();
  }
}

TEST(Identify, PositionsOfAnotherRobot) {
  RunLog log = test::synthetic_log(setup().robot, excitation(), 0.005, 9);
  for (auto& r : log.rows) r.d[1] += 1.0;  // a metre off: no platform pose
  try {
    fit(setup().robot, {log}, {});
    FAIL();
  } catch (const IdentifyError& e) {
    EXPECT_NE(std::string(e.what()).find("measured slider positions"), std::string::npos) << e.what();
  }
}

TEST(Excitation, StaysWithinEveryLimitAndIsWellConditioned) {
  const FourierTrajectory& f = excitation();
  const TrajectoryPoint start = f.sample(0.0), end = f.sample(f.duration());
  EXPECT_LT(start.v.norm() + start.a.norm(), 1e-12);  // rest to rest
  EXPECT_LT(end.v.norm() + end.a.norm(), 1e-9);
  EXPECT_LT((end.p - start.p).norm(), 1e-12);
  EXPECT_FALSE(check_motion(setup().robot, f, 1000.0, setup().config.limits).has_value());
  // Better conditioned than the paper's load test.
  std::vector<Observation> ex, lx;
  const SpiralPath loadx = *paper_trajectory("load-x");
  Data data;
  const auto obs = [&](const Trajectory& p, std::vector<Observation>& out) {
    for (double t = 0; t <= p.duration(); t += 0.01) {
      const TrajectoryPoint pt = p.sample(t);
      ASSERT_EQ(kinematics(setup().robot, data, pt.p, pt.v, pt.a), Status::Ok);
      out.push_back({t, data.d, data.d_dot, data.d_ddot, Vec3::Zero()});
    }
  };
  obs(f, ex);
  obs(loadx, lx);
  const double c_ex = excitation_of(setup().robot, ex).condition, c_lx = excitation_of(setup().robot, lx).condition;
  EXPECT_LT(c_ex, 0.75 * c_lx) << "excitation " << c_ex << ", load-x " << c_lx;
}
