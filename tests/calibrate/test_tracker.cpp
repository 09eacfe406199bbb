// The simulated machine as built and its tracker: the config's sim.tracker
// keys; the plant and the drives' encoder zeros follow sim.plant's own home
// offsets (the controller reads d_true − home_machine + home_model); the
// tracker measures once per stand-still, in its own frame, with its noise.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "lindelta/canopen/units.hpp"
#include "lindelta/config/load.hpp"
#include "lindelta/model/data.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/sim/rig.hpp"
#include "lindelta/sim/tracker.hpp"

using namespace lindelta;
namespace fs = std::filesystem;

namespace {

const std::string src = LINDELTA_SOURCE_DIR;

std::string config_with(const std::string& tracker) {
  std::ifstream in(src + "/config/lindelta.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string t = ss.str();
  t.replace(t.find("urdf: lindelta.urdf"), 19, "urdf: " + src + "/config/lindelta.urdf");
  t.replace(t.find("  seed: 1 "), 10, tracker + "\n  seed: 1 ");
  return t;
}

std::string error_of(const std::string& yaml) {
  try {
    parse_setup(yaml, "t.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(TrackerConfig, ReadsSimTracker) {
  const lindelta::Setup s = parse_setup(config_with("  tracker: {noise: 2.0e-5, settle: 0.3, frame: {xyz: [1, 2, 0.5], rpy: [0, 0.1, 3]}}"),
                              "t.yaml");
  ASSERT_TRUE(s.config.sim.tracker.has_value());
  EXPECT_EQ(s.config.sim.tracker->noise, 2e-5);
  EXPECT_EQ(s.config.sim.tracker->settle, 0.3);
  EXPECT_EQ(s.config.sim.tracker->xyz, Vec3(1, 2, 0.5));
  EXPECT_EQ(s.config.sim.tracker->rpy, Vec3(0, 0.1, 3));
  EXPECT_FALSE(parse_setup(config_with(""), "t.yaml").config.sim.tracker.has_value());
  EXPECT_NE(error_of(config_with("  tracker: {noise: -1}")).find("sim.tracker.noise"), std::string::npos);
  EXPECT_NE(error_of(config_with("  tracker: {noise: 0.5}")).find("sim.tracker.noise"), std::string::npos);
  EXPECT_NE(error_of(config_with("  tracker: {nois: 0}")).find("nois"), std::string::npos);
  EXPECT_NE(error_of(config_with("  tracker: {frame: {xyz: [1, 2]}}")).find("sim.tracker.frame.xyz"), std::string::npos);
  EXPECT_NE(error_of(config_with("  tracker: {settle: 0}")).find("sim.tracker.settle"), std::string::npos);
}

TEST(MachineAsBuilt, EncoderZerosAreTheMachinesOwn) {
  const lindelta::Setup model = load_setup(src + "/config/calib/model.yaml");
  const lindelta::Setup machine = load_setup(src + "/config/calib/machine.yaml");
  ASSERT_TRUE(model.config.sim.machine_home_offset.has_value());
  const Vec3 start(0.02, -0.03, -0.88);
  sim::Rig rig(model.robot, model.config.sim, model.config.axis, start);
  Data data;
  ASSERT_EQ(inverse_kinematics(*model.config.sim.machine, data, start), Status::Ok);
  // The platform stands where the machine's own geometry puts it.
  EXPECT_LT((rig.plant().platform() - start).norm(), 1e-12);
  for (std::size_t i = 0; i < 3; ++i) {
    const canopen::AxisConfig& a = model.config.axis[i];
    const canopen::AxisScaling sc{a.counts_per_rev, a.pulley_radius, a.polarity, a.home_offset, a.rated_torque};
    const double read = sc.to_metres(rig.drive(static_cast<int>(i)).position_counts());
    const double want = data.d[static_cast<int>(i)] - machine.config.axis[i].home_offset + a.home_offset;
    EXPECT_NEAR(read, want, 0.5 / sc.counts_per_metre() + 1e-12) << "axis " << i;
    EXPECT_NEAR((*model.config.sim.machine_home_offset)[i], machine.config.axis[i].home_offset, 0);
  }
}

sim::Tracker make(const sim::TrackerConfig& c, std::size_t capacity = 64) {
  std::array<canopen::AxisConfig, 3> axes{};
  for (auto& a : axes) {
    a.counts_per_rev = 1048576;
    a.pulley_radius = 0.031;
    a.polarity = 1;
    a.home_offset = 0.3;
    a.rated_torque = 0.64;
  }
  axes[1].polarity = -1;
  return sim::Tracker(c, axes, 1e-3, 5, capacity);
}

TEST(Tracker, MeasuresOncePerStandStillInItsFrame) {
  sim::TrackerConfig c;
  c.xyz = Vec3(1.0, -0.5, 0.2);
  c.rpy = Vec3(0.1, -0.05, 2.0);
  c.settle = 0.1;
  sim::Tracker t = make(c);
  const Vec3 P(0.05, 0.02, -0.9);
  const std::array<std::int32_t, 3> counts{1000, -2000, 3000};
  for (int k = 0; k < 99; ++k) t.observe(P, counts, true);  // not yet still for 0.1 s
  EXPECT_EQ(t.rows().size(), 0u);
  for (int k = 0; k < 300; ++k) t.observe(P, counts, true);  // still: one measurement only
  ASSERT_EQ(t.rows().size(), 1u);
  const sim::Tracker::Row& r = t.rows()[0];
  const Mat3 R = sim::rpy_matrix(c.rpy);
  EXPECT_LT((R * r.exact + c.xyz - P).norm(), 1e-15);
  EXPECT_EQ(r.measured, r.exact);  // no noise
  const double per_m = 1048576 / (2 * M_PI * 0.031);
  EXPECT_NEAR(r.d[0], 0.3 + 1000 / per_m, 1e-15);
  EXPECT_NEAR(r.d[1], 0.3 + 2000 / per_m, 1e-15);  // polarity −1
  // Moving, then still again elsewhere: the next hold; unarmed: nothing.
  for (int k = 0; k < 50; ++k) t.observe(P + Vec3(0, 0, 1e-4 * k), counts, true);
  for (int k = 0; k < 200; ++k) t.observe(P + Vec3(0, 0, 0.005), counts, true);
  EXPECT_EQ(t.rows().size(), 2u);
  for (int k = 0; k < 50; ++k) t.observe(P + Vec3(0, 1e-4 * k, 0), counts, false);
  for (int k = 0; k < 200; ++k) t.observe(P + Vec3(0, 0.005, 0), counts, false);
  EXPECT_EQ(t.rows().size(), 2u);
  EXPECT_EQ(t.csv().substr(0, t.csv().find('\n')), "d1,d2,d3,x,y,z,x_exact,y_exact,z_exact,home1,home2,home3");
}

TEST(Tracker, NoiseHasItsStandardDeviationAndRowsBeyondTheCapacityAreCounted) {
  sim::TrackerConfig c;
  c.noise = 1e-5;
  c.settle = 0.002;
  sim::Tracker t = make(c, 2000);
  for (int hold = 0; hold < 2100; ++hold) {
    const Vec3 P(0, 0, -0.9 + (hold % 2) * 0.01);
    for (int k = 0; k < 4; ++k) t.observe(P, {0, 0, 0}, true);
  }
  EXPECT_EQ(t.rows().size(), 2000u);
  EXPECT_EQ(t.missed(), 100u);
  double sum = 0, sq = 0;
  for (const auto& r : t.rows())
    for (int k = 0; k < 3; ++k) {
      const double e = r.measured[k] - r.exact[k];
      sum += e;
      sq += e * e;
    }
  const double n = 6000, sd = std::sqrt(sq / n);
  EXPECT_NEAR(sd, 1e-5, 0.05e-5);       // 6000 samples: ±1.8 % at 2σ
  EXPECT_NEAR(sum / n, 0, 0.05e-5);
}

}  // namespace
