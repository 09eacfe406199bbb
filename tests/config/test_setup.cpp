// load_setup: the shipped YAML + URDF give lindelta-ref exactly, and the
// values a user writes reach the Robot and the ControllerConfig.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "lindelta/config/controller_config.hpp"
#include "lindelta/config/error.hpp"
#include "lindelta/config/load.hpp"
#include "temp_dir.hpp"

using namespace lindelta;
namespace fs = std::filesystem;

namespace {

const std::string kSource = LINDELTA_SOURCE_DIR;
const std::string kYaml = kSource + "/config/lindelta.yaml";

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t f = text.find(from);
  EXPECT_NE(f, std::string::npos) << from;
  if (f != std::string::npos) text.replace(f, from.size(), to);
  return text;
}

TEST(Setup, ShippedFilesAreTheReferenceRobotExactly) {
  const lindelta::Setup s = load_setup(kYaml);
  const Robot ref = reference_robot();
  const Robot& r = s.robot;
  EXPECT_EQ(r.name, ref.name);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    EXPECT_LT((r.chain[i].f0 - ref.chain[i].f0).norm(), 1e-12);
    EXPECT_LT((r.chain[i].s - ref.chain[i].s).norm(), 1e-12);
    EXPECT_LT((r.chain[i].b - ref.chain[i].b).norm(), 1e-12);
    EXPECT_NEAR(r.chain[i].l, ref.chain[i].l, 1e-12);
    EXPECT_EQ(r.chain[i].m_s, ref.chain[i].m_s);
    EXPECT_EQ(r.chain[i].m_l, ref.chain[i].m_l);
    EXPECT_EQ(r.chain[i].d_min, ref.chain[i].d_min);
    EXPECT_EQ(r.chain[i].d_max, ref.chain[i].d_max);
    // Drives bit for bit: r = 0.031, J_m = 0.42e-4 + 0.05e-4 + 1.20e-4, friction off.
    EXPECT_EQ(r.drive[i].r, ref.drive[i].r);
    EXPECT_EQ(r.drive[i].J_m, ref.drive[i].J_m);
    EXPECT_EQ(r.drive[i].F_c, 0.0);
    EXPECT_EQ(r.drive[i].F_v, 0.0);
    EXPECT_EQ(r.drive[i].w_c, ref.drive[i].w_c);
  }
  EXPECT_EQ(r.m_p, ref.m_p);
  EXPECT_EQ(r.m_load, ref.m_load);
  EXPECT_EQ(r.g, ref.g);
  EXPECT_EQ(r.singular.min_transmission, ref.singular.min_transmission);
  EXPECT_EQ(r.singular.min_det_Jx, ref.singular.min_det_Jx);
}

TEST(Setup, ShippedControllerConfig) {
  const ControllerConfig c = load_setup(kYaml).config;
  EXPECT_EQ(c.config_path, kYaml);
  EXPECT_EQ(fs::path(c.urdf_path), fs::path(kSource + "/config/lindelta.urdf").lexically_normal());
  EXPECT_EQ(c.cycle_rate, 1000.0);
  EXPECT_EQ(c.mode, DriveMode::Csp);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(c.axis[i].node_id, i + 1);
    EXPECT_EQ(c.axis[i].counts_per_rev, 1048576.0);  // 20-bit
    EXPECT_EQ(c.axis[i].polarity, 1);
    EXPECT_EQ(c.axis[i].home_offset, 0.30);
    EXPECT_EQ(c.axis[i].rated_torque, 0.64);
    EXPECT_EQ(c.axis[i].max_torque, 1.91);
  }
  EXPECT_EQ(c.gains.kp, Vec3::Constant(2500));
  EXPECT_EQ(c.gains.kd, Vec3::Constant(100));
  EXPECT_EQ(c.limits.max_velocity, 1.0);
  EXPECT_EQ(c.limits.max_acceleration, 30.0);
  EXPECT_EQ(c.limits.max_torque, Vec3::Constant(1.91));
  EXPECT_EQ(c.limits.approach_speed, 0.05);
  EXPECT_EQ(c.bus.interface, "vcan0");
  EXPECT_EQ(c.bus.bitrate, 1000000);
  EXPECT_EQ(c.bus.sdo_timeout, 0.5);
  EXPECT_EQ(c.bus.boot_timeout, 5.0);
  EXPECT_EQ(c.bus.heartbeat_period, 0.05);
  EXPECT_EQ(c.bus.heartbeat_timeout, 0.15);
  EXPECT_EQ(c.sim.substeps, 10);
  EXPECT_EQ(c.sim.seed, 1u);
  EXPECT_FALSE(c.sim.friction);
}

// The default path is relative to the working directory; the URDF path in it
// is relative to the YAML file, wherever the program runs from.
TEST(Setup, DefaultPathAndUrdfRelativeToTheYamlFile) {
  const fs::path old = fs::current_path();
  fs::current_path(kSource);
  const lindelta::Setup a = load_setup(default_config_path);
  fs::current_path(kSource + "/tests");
  const lindelta::Setup b = load_setup("../config/lindelta.yaml");
  fs::current_path(old);
  EXPECT_EQ(fs::path(a.config.urdf_path), fs::path("config/lindelta.urdf"));
  EXPECT_EQ(fs::path(b.config.urdf_path), fs::path("../config/lindelta.urdf"));
  EXPECT_EQ(a.robot.chain[2].f0, b.robot.chain[2].f0);

  // A copy elsewhere, its URDF in a sub-folder next to it.
  test::TempDir dir("relative");
  fs::create_directories(dir.path() / "robots");
  fs::copy_file(kSource + "/config/lindelta.urdf", dir.path() / "robots" / "mine.urdf");
  const std::string yaml =
      replaced(slurp(kYaml), "urdf: lindelta.urdf", "urdf: robots/mine.urdf");
  std::ofstream(dir.path() / "mine.yaml") << yaml;
  const lindelta::Setup c = load_setup((dir.path() / "mine.yaml").string());
  EXPECT_EQ(fs::path(c.config.urdf_path), dir.path() / "robots" / "mine.urdf");
  EXPECT_EQ(c.robot.chain[1].s, a.robot.chain[1].s);
}

// What the user writes arrives where the controller reads it.
TEST(Setup, ValuesReachRobotAndConfig) {
  std::string y = slurp(kYaml);
  y = replaced(y, "payload: 0.0", "payload: 0.1");
  y = replaced(y, "min_transmission: 0.2", "min_transmission: 0.25");
  y = replaced(y, "mode: csp", "mode: cst");
  y = replaced(y, "kp: [2500, 2500, 2500]", "kp: 900");  // one number for all axes
  y = replaced(y, "kd: [100, 100, 100]", "kd: [60, 61, 62]");
  y = replaced(y, "position: [0.30, 0.90]", "position: [0.32, 0.88]");
  // axes[1] only: the second occurrence of each per-axis line.
  const auto second = [&](const std::string& from, const std::string& to) {
    const std::size_t a = y.find("- node_id: 2");
    const std::size_t f = y.find(from, a);
    ASSERT_NE(f, std::string::npos);
    y.replace(f, from.size(), to);
  };
  second("pulley_radius: 0.031", "pulley_radius: 0.0305");
  second("inertia: {rotor: 0.42e-4, coupling: 0.05e-4, pulley: 1.20e-4}",
         "inertia: {rotor: 0.5e-4, coupling: 0.1e-4, pulley: 1.0e-4}");
  second("friction: {coulomb: 0.0, viscous: 0.0, smoothing: 0.05}",
         "friction: {coulomb: 0.03, viscous: 0.001, smoothing: 0.1}");
  second("polarity: 1", "polarity: -1");
  second("home_offset: 0.30", "home_offset: 0.2975");
  y = replaced(y, "interface: vcan0", "interface: can1");
  y = replaced(y, "mass_mismatch: 0.0", "mass_mismatch: 0.05");
  y = replaced(y, "friction: false", "friction: true");
  y = replaced(y, "seed: 1", "seed: 42");
  const lindelta::Setup s = parse_setup(y, kYaml);  // named as the shipped file: same URDF
  EXPECT_EQ(s.robot.m_load, 0.1);
  EXPECT_EQ(s.robot.singular.min_transmission, 0.25);
  EXPECT_EQ(s.config.mode, DriveMode::Cst);
  EXPECT_EQ(s.config.gains.kp, Vec3::Constant(900));
  EXPECT_EQ(s.config.gains.kd, Vec3(60, 61, 62));
  for (const Chain& ch : s.robot.chain) {
    EXPECT_EQ(ch.d_min, 0.32);
    EXPECT_EQ(ch.d_max, 0.88);
  }
  EXPECT_EQ(s.robot.drive[1].r, 0.0305);
  EXPECT_EQ(s.robot.drive[1].J_m, 0.5e-4 + 0.1e-4 + 1.0e-4);
  EXPECT_EQ(s.robot.drive[1].F_c, 0.03);
  EXPECT_EQ(s.robot.drive[1].F_v, 0.001);
  EXPECT_EQ(s.robot.drive[1].w_c, 0.1);
  EXPECT_EQ(s.robot.drive[0].r, 0.031);  // the others untouched
  EXPECT_EQ(s.robot.drive[2].F_c, 0.0);
  EXPECT_EQ(s.config.axis[1].polarity, -1);
  EXPECT_EQ(s.config.axis[0].polarity, 1);
  EXPECT_EQ(s.config.axis[1].home_offset, 0.2975);
  EXPECT_EQ(s.config.bus.interface, "can1");
  EXPECT_EQ(s.config.sim.mass_mismatch, 0.05);
  EXPECT_TRUE(s.config.sim.friction);
  EXPECT_EQ(s.config.sim.seed, 42u);
}

TEST(Setup, OptionalSectionsFallBackToDefaults) {
  std::string y = slurp(kYaml);
  y = y.substr(0, y.find("\nsim:"));  // no sim section
  std::string kept;  // drop the axes' friction lines
  std::istringstream lines(y);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("    friction:", 0) != 0) kept += line + "\n";
  y = kept;
  y = replaced(y, "  position: [0.30, 0.90]", "");
  const lindelta::Setup s = parse_setup(y, kYaml);
  const sim::PlantConfig sim;
  EXPECT_EQ(s.config.sim.substeps, sim.substeps);
  EXPECT_EQ(s.config.sim.mass_mismatch, sim.mass_mismatch);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s.robot.drive[i].F_c, 0.0);
    EXPECT_EQ(s.robot.chain[i].d_min, 0.30);  // the URDF's travel
    EXPECT_EQ(s.robot.chain[i].d_max, 0.90);
  }
}

TEST(Setup, LifecycleAndFollowingErrorKeys) {
  std::string y = slurp(kYaml);
  y = replaced(y, "  standstill_cycles: 20 ", "  standstill_cycles: 35 ");
  y = replaced(y, "  final_state: disable_voltage", "  final_state: shutdown");
  y = replaced(y, "    window: 0.004 ", "    window: 0.002 ");
  const lindelta::Setup s = parse_setup(y, kYaml);
  EXPECT_EQ(s.config.lifecycle.standstill_cycles, 35);
  EXPECT_EQ(s.config.lifecycle.final_state, controller::FinalState::Shutdown);
  EXPECT_EQ(s.config.following_error.window, 0.002);
  EXPECT_EQ(s.config.lifecycle.enable_timeout, 2.0);
  // Both sections are optional: without them, the defaults.
  std::string none = slurp(kYaml);
  none.erase(none.find("\nlifecycle:"), none.find("\n# The simulated robot") - none.find("\nlifecycle:"));
  none.erase(none.find("  following_error:"), none.find("\nlimits:") - none.find("  following_error:"));
  const lindelta::Setup d = parse_setup(none, kYaml);
  EXPECT_EQ(d.config.lifecycle.standstill_cycles, controller::LifecycleConfig{}.standstill_cycles);
  EXPECT_EQ(d.config.following_error.window, FollowingErrorLimit{}.window);
  try {
    parse_setup(replaced(slurp(kYaml), "  final_state: disable_voltage", "  final_state: off"), kYaml);
    ADD_FAILURE() << "accepted final_state: off";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("lifecycle.final_state"), std::string::npos) << e.what();
  }
}

// sim.engine picks who integrates the simulated robot; anything else is
// refused on its line; the plant's URDF is its own setup's (sim.plant), else
// the model's.
TEST(Setup, SimEngineKey) {
  EXPECT_EQ(load_setup(kYaml).config.sim.engine, sim::Engine::Lindelta);
  const std::string y = slurp(kYaml);
  const lindelta::Setup p = parse_setup(replaced(y, "  engine: lindelta ", "  engine: pinocchio "), kYaml);
  EXPECT_EQ(p.config.sim.engine, sim::Engine::Pinocchio);
  EXPECT_EQ(p.config.sim.machine_urdf, p.config.urdf_path);
  std::size_t line = 1;  // the key's own line in the shipped file
  for (std::size_t i = 0; i < y.find("  engine: lindelta "); ++i) line += y[i] == '\n';
  try {
    parse_setup(replaced(y, "  engine: lindelta ", "  engine: mujoco "), kYaml);
    ADD_FAILURE() << "accepted sim.engine: mujoco";
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("lindelta.yaml:" + std::to_string(line) + ": sim.engine: must be lindelta"), std::string::npos) << w;
    EXPECT_NE(w.find("got 'mujoco'"), std::string::npos) << w;
  }
}

// drives: reaches the master's config; a name that is not a register bit or an
// error-code class is refused on its line.
TEST(Setup, DrivesSectionReachesTheMaster) {
  std::string y = slurp(kYaml);
  y = replaced(y, "  quick_stop_option: 6 ", "  quick_stop_option: 2 ");
  y = replaced(y, "  quick_stop_deceleration: 0 ", "  quick_stop_deceleration: 25 ");
  y = replaced(y, "  emcy_stop_register: generic ", "  emcy_stop_register: \"generic, communication\" ");
  y = replaced(y, "  emcy_stop_classes: \"\" ", "  emcy_stop_classes: temperature voltage ");
  const canopen::MasterConfig m = master_config(parse_setup(y, kYaml).config);
  ASSERT_TRUE(m.quick_stop.option_code);
  EXPECT_EQ(*m.quick_stop.option_code, 2);
  EXPECT_EQ(m.quick_stop.deceleration, 25.0);
  EXPECT_EQ(m.emcy.stop_register_bits, canopen::error_register::generic | canopen::error_register::communication);
  EXPECT_EQ(m.emcy.stop_classes, canopen::EmcyPolicy::bit(canopen::EmcyClass::Temperature) |
                                     canopen::EmcyPolicy::bit(canopen::EmcyClass::Voltage));
  const canopen::MasterConfig shipped = master_config(parse_setup(slurp(kYaml), kYaml).config);
  EXPECT_EQ(*shipped.quick_stop.option_code, 6);
  EXPECT_EQ(shipped.quick_stop.deceleration, 0.0);
  EXPECT_EQ(shipped.emcy.stop_register_bits, canopen::error_register::generic);
  EXPECT_EQ(shipped.emcy.stop_classes, 0u);
  const std::string bad = replaced(slurp(kYaml), "  emcy_stop_classes: \"\" ", "  emcy_stop_classes: thermal ");
  try {
    parse_setup(bad, kYaml);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("drives.emcy_stop_classes"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unknown name 'thermal'"), std::string::npos) << e.what();
    EXPECT_GT(e.line(), 0);
  }
  EXPECT_THROW(parse_setup(replaced(slurp(kYaml), "  quick_stop_option: 6 ", "  quick_stop_option: 9 "), kYaml),
               ConfigError);
}

// sim.drive: a named profile, overrides for all three, per-axis ones on top.
TEST(Setup, SimulatedDriveProfiles) {
  const lindelta::Setup shipped = load_setup(kYaml);
  for (const sim::DriveProfile& p : shipped.config.sim.drives) {
    EXPECT_EQ(p.boot_time, sim::DriveProfile::lenient().boot_time);
    EXPECT_FALSE(p.sync_loss);
  }
  std::string y = replaced(slurp(kYaml), "    profile: lenient ", "    profile: strict  ");
  y = replaced(y, "    # sdo_latency: 0.005 ", "    sdo_latency: 0.008   ");
  y = replaced(y, "    # axes:                        # optional", "    axes:                          # optional");
  y = replaced(y, "    #   - {}                       #   its", "      - {}                         #   its");
  y = replaced(y, "    #   - {sdo_latency: 0.02}", "      - {sdo_latency: 0.02, quick_stop_option: 6}");
  y = replaced(y, "    #   - {profile: strict}", "      - {profile: lenient}");
  const lindelta::Setup s = parse_setup(y, kYaml);
  const auto& d = s.config.sim.drives;
  EXPECT_EQ(d[0].boot_time, sim::DriveProfile::strict().boot_time);
  EXPECT_TRUE(d[0].sync_loss);
  EXPECT_EQ(d[0].sdo_latency, 0.008);
  EXPECT_EQ(d[1].sdo_latency, 0.02);
  EXPECT_EQ(d[1].quick_stop_option, 6);
  EXPECT_TRUE(d[1].sync_mismatch_fault);
  EXPECT_EQ(d[2].boot_time, sim::DriveProfile::lenient().boot_time);  // its own profile ...
  EXPECT_EQ(d[2].sdo_latency, 0.008);                                 // ... under the common overrides
  EXPECT_EQ(d[0].quick_stop_option, 2);
}

TEST(Setup, SimulatedDriveProfileErrorsNameFileLineAndKey) {
  const std::string base = slurp(kYaml);
  struct Case {
    std::string from, to, message;
  };
  const Case cases[] = {
      {"    profile: lenient ", "    profile: typical ", "sim.drive.profile: must be strict or lenient (got 'typical')"},
      {"    # sdo_latency: 0.005 ", "    sdo_latncy: 0.005    ", "sim.drive.sdo_latncy: unknown key 'sdo_latncy' (did you mean 'sdo_latency'?)"},
      {"    # quick_stop_option: 2 ", "    quick_stop_option: 9   ", "sim.drive.quick_stop_option: must be in [0, 8] (got 9)"},
      {"    # brake_engage_delay: 0.05 ", "    brake_engage_delay: -1     ", "sim.drive.brake_engage_delay:"},
      {"    # axes:                        # optional", "    axes: []                       # optional",
       "sim.drive.axes: must be a list of 3 entries (got 0)"},
  };
  for (const Case& c : cases) {
    try {
      parse_setup(replaced(base, c.from, c.to), kYaml);
      ADD_FAILURE() << "accepted: " << c.to;
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(c.message), std::string::npos) << what;
      EXPECT_NE(what.find(kYaml + ":"), std::string::npos) << what;
    }
  }
}

}  // namespace
