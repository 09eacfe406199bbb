// The fit against scipy.optimize.least_squares (python3-scipy) on the same
// residuals with its own parameterisation, forward kinematics and frame
// convention (tests/calibrate/scipy_calibrate.py), on a stored campaign of the
// simulated machine as built (config/calib: 60 designed poses, a tracker 1.7 m
// away, turned and tilted, 10 µm noise), both frames; and both against the
// hidden machine's true numbers. A missing scipy fails this test.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "lindelta/calibrate/calibrate.hpp"
#include "lindelta/config/load.hpp"
#include "lindelta/sim/tracker.hpp"

using namespace lindelta;
using namespace lindelta::calibrate;
namespace fs = std::filesystem;

namespace {

const std::string src = LINDELTA_SOURCE_DIR;

std::string python() {
  const char* env = std::getenv("LINDELTA_PYTHON");
  if (env && *env) return env;
  return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

std::vector<double> scipy_fit(const Setup& model, const MeasurementFile& f, bool external) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("lindelta-scipy-cal-{}-{}", ::getpid(), external);
  fs::create_directories(dir);
  const Geometry g = geometry_of(model);
  {
    std::ofstream in(dir / "in.txt");
    in << (external ? 1 : 0) << "\n";
    for (std::size_t i = 0; i < 3; ++i) {
      const Chain& ch = model.robot.chain[i];
      in << fmt::format("{:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n",
                        g.f0[i].x(), g.f0[i].y(), g.f0[i].z(), g.s[i].x(), g.s[i].y(), g.s[i].z(), g.b[i].x(), g.b[i].y(),
                        g.b[i].z(), g.l[static_cast<int>(i)], g.home[static_cast<int>(i)], ch.d_min, ch.d_max);
    }
    for (const Measurement& m : f.rows)
      in << fmt::format("{:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", m.rho.x(), m.rho.y(), m.rho.z(), m.m.x(), m.m.y(), m.m.z());
  }
  const std::string cmd = fmt::format("'{}' '{}/tests/calibrate/scipy_calibrate.py' '{}' '{}'", python(), src,
                                      (dir / "in.txt").string(), (dir / "out.txt").string());
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd << " failed: python3-scipy is needed (tools/setup.sh installs it)";
  std::vector<double> out;
  std::ifstream o(dir / "out.txt");
  for (double v; o >> v;) out.push_back(v);
  fs::remove_all(dir);
  return out;
}

// The hidden machine's numbers in the calibration's conventions.
std::vector<Estimate> truth(const Setup& model, bool external) {
  const Setup machine = load_setup(src + "/config/calib/machine.yaml");
  Geometry g = geometry_of(machine);
  RigidFrame device;  // device → the machine's base frame
  if (external && model.config.sim.tracker) {
    device.R = sim::rpy_matrix(model.config.sim.tracker->rpy);
    device.t = model.config.sim.tracker->xyz;
  }
  const Geometry nominal = geometry_of(model);
  if (external) gauge(nominal, model.robot, g, device);
  return identified_numbers(nominal, g, external ? std::optional<RigidFrame>(device) : std::nullopt);
}

void compare(bool external) {
  const Setup model = load_setup(src + (external ? "/config/calib/model.yaml" : "/config/calib/model-base.yaml"));
  const std::string file = src + (external ? "/tests/calibrate/data/campaign-meas.csv" : "/tests/calibrate/data/campaign-meas-base.csv");
  const MeasurementFile f = read_measurements(file, geometry_of(model).home);
  CalibrateOptions opt;
  opt.frame = external ? FrameMode::External : FrameMode::Base;
  const Calibration cal = fit(model, {f}, opt);
  const std::vector<double> sp = scipy_fit(model, f, external);
  const std::vector<Estimate> want = truth(model, external);
  ASSERT_EQ(sp.size(), cal.estimates.size() + 1);
  ASSERT_EQ(want.size(), cal.estimates.size());
  fmt::print("{} ({} poses, --frame {}):\n{:<12} {:>15} {:>15} {:>15} {:>9} {:>9} {:>11}\n", file, f.rows.size(),
             external ? "external" : "base", "", "true", "lindelta", "scipy", "σ", "(l−t)/σ", "l−scipy");
  for (std::size_t q = 0; q < cal.estimates.size(); ++q) {
    const Estimate& e = cal.estimates[q];
    fmt::print("{:<12} {:>15.6f} {:>15.6f} {:>15.6f} {:>9.6f} {:>+9.2f} {:>+11.2e}  {}\n", e.name, want[q].value, e.value, sp[q],
               e.stddev, (e.value - want[q].value) / e.stddev, e.value - sp[q], e.unit);
    // The same minimum: far inside the standard deviation.
    EXPECT_NEAR(e.value, sp[q], 1e-3 * e.stddev) << e.name;
    // The machine as built, within what the noise allows (its conventions applied).
    EXPECT_LT(std::abs(e.value - want[q].value), 4.5 * e.stddev) << e.name;
  }
  fmt::print("residual RMS: lindelta {:.6f} mm, scipy {:.6f} mm\n", cal.after.rms * 1e3, sp.back());
  EXPECT_NEAR(cal.after.rms * 1e3, sp.back(), 1e-6);
}

TEST(CalibrateScipy, SameFitAsLeastSquaresDeviceFrame) { compare(true); }
TEST(CalibrateScipy, SameFitAsLeastSquaresBaseFrame) { compare(false); }

}  // namespace
