// sim.engine: pinocchio against lindelta's model: the same machine (the
// shipped URDF + YAML), two independent dynamics. Pinocchio's constrained
// forward dynamics of the URDF's tree must give the sliders' accelerations of
// lindelta's closed-form M d̈ = τ − c − G − τ_f at states all over the
// workspace; a whole load-x run on the Pinocchio plant must track, keep its
// loops closed and show measured torque matching the model's.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "lindelta/config/load.hpp"
#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/run/run.hpp"
#include "lindelta/sim/make_plant.hpp"
#include "lindelta/sim/pinocchio_plant.hpp"

using namespace lindelta;

namespace {

lindelta::Setup shipped() { return load_setup(std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml"); }

sim::PinocchioPlant make(const lindelta::Setup& s) {
  return sim::PinocchioPlant(s.robot, s.config.sim, s.config.axis, s.config.urdf_path);
}

// Random reachable states: P in the working box, Ṗ up to 1 m/s, τ up to 1.5 N·m.
struct State {
  Vec3 d, dd, tau;
};
std::vector<State> states(const Robot& robot, int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<State> out;
  Data data;
  while (static_cast<int>(out.size()) < n) {
    const Vec3 P(0.15 * u(rng), 0.15 * u(rng), -0.9 + 0.08 * u(rng));
    const Vec3 Pd(u(rng), u(rng), u(rng));
    if (inverse_dynamics(robot, data, P, Pd, Vec3::Zero()) != Status::Ok) continue;
    out.push_back({data.d, data.d_dot, Vec3(1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng))});
  }
  return out;
}

// Two independent routes to the same mechanism: lindelta's closed-form
// M d̈ = τ − c − G − τ_f and Pinocchio's KKT solve of the URDF's tree with its
// closures (the link as one body with the parallelogram's tensor,
// (m_l l²/12)(E − e eᵀ)). Measured: 3.5e-10 relative at worst (the assembly's
// tolerance). A missing rotor inertia (armature) is ~15 % off, the URDF's old
// rigid two-rod link tensor 0.07 %.
TEST(PinocchioPlant, ForwardDynamicsAgreesWithTheModel) {
  const lindelta::Setup s = shipped();
  sim::PinocchioPlant plant = make(s);
  Data data;
  double worst = 0;
  for (const State& x : states(s.robot, 200)) {
    Vec3 ours, theirs;
    ASSERT_EQ(forward_dynamics(s.robot, data, x.d, x.dd, x.tau, ours), Status::Ok);
    ASSERT_EQ(plant.slider_accelerations(x.d, x.dd, x.tau, theirs), Status::Ok);
    const double rel = (ours - theirs).norm() / ours.norm();
    worst = std::max(worst, rel);
    EXPECT_LT(rel, 1e-8) << "d " << x.d.transpose() << " ḋ " << x.dd.transpose() << "\nlindelta  " << ours.transpose()
                         << "\npinocchio " << theirs.transpose();
  }
  std::printf("max |d̈_lindelta − d̈_pinocchio| / |d̈_lindelta| over 200 states: %.3g\n", worst);
}

// Gravity alone: τ = G(d) from lindelta's model holds the Pinocchio machine at rest.
TEST(PinocchioPlant, TheModelsGravityTorqueHoldsItAtRest) {
  const lindelta::Setup s = shipped();
  sim::PinocchioPlant plant = make(s);
  Data data;
  for (const State& x : states(s.robot, 50)) {
    ASSERT_EQ(joint_state(s.robot, data, x.d, Vec3::Zero()), Status::Ok);
    joint_terms(s.robot, data);
    Vec3 acc;
    ASSERT_EQ(plant.slider_accelerations(x.d, Vec3::Zero(), data.G, acc), Status::Ok);
    EXPECT_LT(acc.norm(), 1e-9) << acc.transpose();
  }
}

TEST(PinocchioPlant, AUrdfWithoutALoopClosureFrameIsOneClearError) {
  lindelta::Setup s = shipped();
  std::ifstream in(s.config.urdf_path);
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string tip = "<link name=\"link_2_tip\"/>";
  ASSERT_NE(xml.find(tip), std::string::npos);
  xml.replace(xml.find(tip), tip.size(), "<link name=\"link_2_end\"/>");
  for (std::size_t p; (p = xml.find("link=\"link_2_tip\"")) != std::string::npos;) xml.replace(p, 17, "link=\"link_2_end\"");
  const std::string bad = ::testing::TempDir() + "/no_tip.urdf";
  std::ofstream(bad) << xml;
  try {
    sim::PinocchioPlant p(s.robot, s.config.sim, s.config.axis, bad);
    FAIL() << "accepted a URDF without link_2_tip";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "pinocchio engine: " + bad + ": no link or frame 'link_2_tip'");
  }
}

// The whole load test on the Pinocchio machine, in both modes: the figures the
// README gives beside the lindelta plant's.
class PinocchioRun : public ::testing::TestWithParam<DriveMode> {};

TEST_P(PinocchioRun, LoadXTracksKeepsItsLoopsClosedAndTorqueMatchesTheModel) {
  sim::use_pinocchio_engine();
  lindelta::Setup s = shipped();
  s.config.sim.engine = sim::Engine::Pinocchio;
  run::RunOptions o;
  o.trajectory = "load-x";
  o.mode = GetParam();
  o.pace = false;
  o.realtime = false;
  o.out_dir = (std::filesystem::temp_directory_path() / ("lindelta-pin-run-" + std::to_string(::getpid()))).string();
  const run::RunResult r = run::run(s, o);
  ASSERT_TRUE(r.completed) << r.error;
  const run::TorqueComparison& p = r.report.path;
  EXPECT_EQ(r.report.sim_engine, "pinocchio");
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE("motor " + std::to_string(i + 1));
    EXPECT_GT(p.rms_model[i], 0.2);
    EXPECT_LT(p.rms_diff[i], 0.01);
    EXPECT_GT(p.correlation[i], 0.999);
    EXPECT_LT(p.rms_tracking[i], 0.2e-3);
    std::printf("motor %d: rms(measured - model) %.5f N·m, peak %.5f, rms(model) %.3f, correlation %.5f, tracking rms %.3f mm\n",
                i + 1, p.rms_diff[i], p.peak_diff[i], p.rms_model[i], p.correlation[i], 1e3 * p.rms_tracking[i]);
  }
  // Baumgarte keeps the closures at round-off over the whole run (measured
  // 2.5e-13 m, 9.4e-11 m/s in both modes; a brake stopping its slider carries
  // the rest of the mechanism with it through the closures).
  EXPECT_LT(r.report.closure_max_m, 1e-10);
  EXPECT_LT(r.report.closure_velocity_max, 1e-8);
  std::printf("loop-closure residual: max %.3g m, rms %.3g m, velocity max %.3g m/s\n", r.report.closure_max_m,
              r.report.closure_rms_m, r.report.closure_velocity_max);
  std::filesystem::remove_all(o.out_dir);
}

INSTANTIATE_TEST_SUITE_P(BothModes, PinocchioRun, ::testing::Values(DriveMode::Csp, DriveMode::Cst),
                         [](const auto& info) { return info.param == DriveMode::Csp ? "csp" : "cst"; });

}  // namespace
