// sim.plant in the config: another setup is loaded as the simulated machine,
// relative to the naming file; a missing file, the file itself or a plant
// that names a plant of its own are errors naming the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "lindelta/config/load.hpp"
#include "lindelta/identify/write_setup.hpp"

using namespace lindelta;
namespace fs = std::filesystem;

namespace {

const std::string kSource = LINDELTA_SOURCE_DIR;

struct Dir {
  fs::path path = fs::temp_directory_path() / ("lindelta-plant-cfg-" + std::to_string(::getpid()));
  Dir() {
    fs::remove_all(path);
    fs::create_directories(path / "sub");
  }
  ~Dir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::string shipped_with(const std::string& sim_extra) {
  std::ifstream in(kSource + "/config/lindelta.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string t = ss.str();
  t.replace(t.find("urdf: lindelta.urdf"), 19, "urdf: " + kSource + "/config/lindelta.urdf");
  t.replace(t.find("  seed: 1 "), 10, sim_extra + "\n  seed: 1 ");
  return t;
}

std::string error_of(const std::string& yaml) {
  try {
    load_setup(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SimPlantConfig, LoadsAnotherMachineRelativeToTheFile) {
  Dir d;
  Robot heavy = load_setup(kSource + "/config/lindelta.yaml").robot;
  heavy.m_p *= 2.0;  // the example: doubled platform mass
  heavy.drive[2].F_c = 0.05;
  identify::write_setup(kSource + "/config/lindelta.yaml", heavy, (d.path / "sub" / "heavy.yaml").string());
  std::ofstream(d.path / "model.yaml") << shipped_with("  plant: sub/heavy.yaml");
  const lindelta::Setup s = load_setup((d.path / "model.yaml").string());
  ASSERT_TRUE(s.config.sim.machine.has_value());
  EXPECT_EQ(s.config.sim.machine->m_p, heavy.m_p);
  EXPECT_EQ(s.config.sim.machine->drive[2].F_c, 0.05);
  EXPECT_EQ(s.robot.m_p, 0.35);
  EXPECT_EQ(fs::path(s.config.sim.machine_setup), (d.path / "sub" / "heavy.yaml").lexically_normal());
  // Absent: no machine, the plant is the model as before.
  EXPECT_FALSE(load_setup(kSource + "/config/lindelta.yaml").config.sim.machine.has_value());
}

TEST(SimPlantConfig, BadPlants) {
  Dir d;
  std::ofstream(d.path / "missing.yaml") << shipped_with("  plant: nowhere.yaml");
  EXPECT_NE(error_of((d.path / "missing.yaml").string()).find("sim.plant: no such file"), std::string::npos)
      << error_of((d.path / "missing.yaml").string());
  std::ofstream(d.path / "self.yaml") << shipped_with("  plant: self.yaml");
  EXPECT_NE(error_of((d.path / "self.yaml").string()).find("names this file itself"), std::string::npos)
      << error_of((d.path / "self.yaml").string());
  std::ofstream(d.path / "inner.yaml") << shipped_with("  plant: self.yaml");
  std::ofstream(d.path / "outer.yaml") << shipped_with("  plant: inner.yaml");
  const std::string nested = error_of((d.path / "outer.yaml").string());
  EXPECT_NE(nested.find("inner.yaml"), std::string::npos) << nested;
  EXPECT_NE(nested.find("may not name a plant of its own"), std::string::npos) << nested;
  std::ofstream(d.path / "broken.yaml") << "robot: [\n";
  std::ofstream(d.path / "names_broken.yaml") << shipped_with("  plant: broken.yaml");
  EXPECT_NE(error_of((d.path / "names_broken.yaml").string()).find("broken.yaml"), std::string::npos);
}
