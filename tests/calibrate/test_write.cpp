// The calibrated setup as written: read back by the loader (every check it
// makes) it is the calibrated geometry, rail directions unit, travel moved
// with the home offsets, everything else the model's; nothing is left behind
// when it cannot be written. And config/calib/machine.yaml is the machine its
// header says.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "lindelta/calibrate/calibrate.hpp"
#include "lindelta/calibrate/error.hpp"
#include "lindelta/calibrate/write_calibration.hpp"
#include "lindelta/config/load.hpp"
#include "lindelta/io/write_error.hpp"

using namespace lindelta;
using namespace lindelta::calibrate;
namespace fs = std::filesystem;

namespace {

const std::string src = LINDELTA_SOURCE_DIR;

struct Scratch {
  fs::path dir = fs::temp_directory_path() / fmt::format("lindelta-cal-write-{}", ::getpid());
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
};

TEST(WriteCalibration, ReadsBackAsTheCalibratedGeometry) {
  Scratch s;
  const std::string model_yaml = src + "/config/calib/model.yaml";
  const lindelta::Setup model = load_setup(model_yaml);
  const Geometry nominal = geometry_of(model);
  // A calibrated geometry: the machine's, split by the conventions (b as drawn).
  const Geometry m = as_built(nominal, {}, 31);
  std::array<Vec3, 3> c;
  for (int i = 0; i < 3; ++i) c[static_cast<std::size_t>(i)] = centre(m, i);
  const Geometry g = split(nominal, c, m.s, m.l);
  const WrittenCalibration w = write_calibration(model_yaml, g, (s.dir / "cal" / "CAL.yaml").string(), "a header\nline two");
  EXPECT_EQ(w.urdf, (s.dir / "cal" / "CAL.urdf").string());
  const lindelta::Setup back = load_setup(w.yaml);
  const Geometry b = geometry_of(back);
  for (std::size_t i = 0; i < 3; ++i) {
    const int k = static_cast<int>(i);
    EXPECT_LT((b.f0[i] - g.f0[i]).norm(), 1e-13);
    EXPECT_LT((b.s[i] - g.s[i]).norm(), 1e-13);
    EXPECT_NEAR(b.s[i].norm(), 1.0, 1e-15);
    EXPECT_EQ(b.b[i], nominal.b[i]);
    EXPECT_NEAR(b.l[k], g.l[k], 1e-13);
    EXPECT_NEAR(b.home[k], g.home[k], 1e-15);
    // The same physical travel, counted from the new encoder zero.
    EXPECT_NEAR(back.robot.chain[i].d_min, 0.30 + g.home[k] - 0.30, 1e-13);
    EXPECT_NEAR(back.robot.chain[i].d_max, 0.90 + g.home[k] - 0.30, 1e-13);
    // Masses and drives are the model's.
    EXPECT_EQ(back.robot.chain[i].m_s, model.robot.chain[i].m_s);
    EXPECT_EQ(back.robot.drive[i].J_m, model.robot.drive[i].J_m);
    EXPECT_EQ(back.config.axis[i].node_id, model.config.axis[i].node_id);
  }
  // sim.plant still names the machine; sim.tracker is kept.
  ASSERT_TRUE(back.config.sim.machine.has_value());
  EXPECT_TRUE(fs::equivalent(back.config.sim.machine_setup, src + "/config/calib/machine.yaml"));
  ASSERT_TRUE(back.config.sim.tracker.has_value());
  EXPECT_EQ(back.config.sim.tracker->noise, 1e-5);
  // The header is at the top; the changes name every file key that moved.
  std::ifstream in(w.yaml);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "# a header");
  std::string all;
  for (const std::string& ch : w.changes) all += ch + "\n";
  for (const char* want : {"rail_1 <origin> (f0_1)", "rail_2 <axis> (s_2)", "link_3_tip (l_3)", "axes[0].home_offset",
                           "rail_3 <limit> (travel)", "limits.position: removed"})
    EXPECT_NE(all.find(want), std::string::npos) << want << " not in\n" << all;
  EXPECT_EQ(all.find("platform_joint"), std::string::npos);
}

TEST(WriteCalibration, LeavesNothingBehindWhenTheRobotIsNotValid) {
  Scratch s;
  Geometry g = geometry_of(load_setup(src + "/config/lindelta.yaml"));
  g.l *= 0.2;  // links that cannot close the loops: the loader refuses the URDF
  const std::string out = (s.dir / "CAL.yaml").string();
  EXPECT_THROW(write_calibration(src + "/config/lindelta.yaml", g, out), ConfigError);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(s.dir / "CAL.urdf"));
}

TEST(WriteCalibration, AnUnwritableFolderIsAWriteError) {
  const Geometry g = geometry_of(load_setup(src + "/config/lindelta.yaml"));
  EXPECT_THROW(write_calibration(src + "/config/lindelta.yaml", g, "/dev/full/cal/CAL.yaml"), io::WriteError);
}

TEST(DemoMachine, IsTheMachineItsHeaderNames) {
  const lindelta::Setup model = load_setup(src + "/config/lindelta.yaml");
  const lindelta::Setup machine = load_setup(src + "/config/calib/machine.yaml");
  const Geometry want = as_built(geometry_of(model), {}, 8), got = geometry_of(machine);
  double worst = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const int k = static_cast<int>(i);
    worst = std::max({worst, (want.f0[i] - got.f0[i]).norm(), (want.s[i] - got.s[i]).norm(), (want.b[i] - got.b[i]).norm(),
                      std::abs(want.l[k] - got.l[k]), std::abs(want.home[k] - got.home[k])});
    // Within the stated errors, and the masses the model's.
    EXPECT_LE((got.f0[i] - geometry_of(model).f0[i]).cwiseAbs().maxCoeff(), 1e-3 + 1e-12);
    EXPECT_LE(std::abs(got.l[k] - 0.6), 0.5e-3 + 1e-12);
    EXPECT_EQ(machine.robot.chain[i].m_s, model.robot.chain[i].m_s);
  }
  EXPECT_LT(worst, 1e-13);
}

}  // namespace
