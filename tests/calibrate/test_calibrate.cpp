// Calibration against a hidden machine of known error (the model's geometry
// with joints, encoder zeros, rail directions and link lengths off), measured
// without the simulated drives at 0, 10 and 50 µm noise, in the base frame and
// through a device frame rotated and shifted.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "lindelta/calibrate/calibrate.hpp"
#include "lindelta/calibrate/poses.hpp"
#include "lindelta/calibrate/validate.hpp"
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

const std::vector<Vec3>& design() {
  static const std::vector<Vec3> p = design_poses(model(), 60).poses;
  return p;
}

const std::vector<Vec3>& held_out() {
  static const std::vector<Vec3> p = workspace_sample(model().robot, 300, 99);
  return p;
}

test::HiddenMachine machine(bool rotated_device, unsigned seed) {
  test::HiddenMachine m;
  m.geometry = as_built(geometry_of(model()), {}, seed);
  if (rotated_device) {
    m.device.R = sim::rpy_matrix(Vec3(0.4, -0.2, 2.1));
    m.device.t = Vec3(1.2, -0.8, 0.3);
  }
  return m;
}

struct Case {
  double noise;
  bool external;
};

class Hidden : public ::testing::TestWithParam<Case> {};

TEST_P(Hidden, RecoversTheMachine) {
  const Case c = GetParam();
  const Geometry nominal = geometry_of(model());
  const test::HiddenMachine m = machine(c.external, 23);
  const MeasurementFile f = test::measure(model().robot, nominal, m, design(), c.noise, 5);
  CalibrateOptions opt;
  opt.frame = c.external ? FrameMode::External : FrameMode::Base;
  const Calibration cal = fit(model(), {f}, opt);

  // The truth in the calibration's conventions.
  Geometry tg = m.geometry;
  RigidFrame tf = m.device;
  if (c.external) gauge(nominal, model().robot, tg, tf);
  std::array<Vec3, 3> centres;
  for (int i = 0; i < 3; ++i) centres[static_cast<std::size_t>(i)] = centre(tg, i);
  const Geometry truth = split(nominal, centres, tg.s, tg.l);
  const std::vector<Estimate> want = identified_numbers(nominal, truth, c.external ? std::optional<RigidFrame>(tf) : std::nullopt);
  ASSERT_EQ(want.size(), cal.estimates.size());
  for (std::size_t q = 0; q < want.size(); ++q) {
    const Estimate& e = cal.estimates[q];
    const double err = e.value - want[q].value;
    fmt::print("{:<12} true {:>14.6f}  identified {:>14.6f}  σ {:.6f}  err/σ {:+.2f}\n", e.name, want[q].value, e.value, e.stddev,
               e.stddev > 0 ? err / e.stddev : 0);
    if (c.noise == 0) {
      EXPECT_NEAR(e.value, want[q].value, 1e-6) << e.name;
    } else {
      EXPECT_LT(std::abs(err), 4.5 * e.stddev + 1e-9) << e.name;
    }
  }
  const test::WorkspaceError before = test::workspace_error(model().robot, nominal, cal.frame_nominal, m, held_out());
  const test::WorkspaceError after = test::workspace_error(model().robot, cal.geometry, cal.frame, m, held_out());
  fmt::print("noise {} µm, {}: workspace error before RMS {:.3f} mm max {:.3f} mm → after RMS {:.4f} mm max {:.4f} mm; "
             "fit RMS {:.4f} mm, σ {:.4f} mm, rank {} cond {:.1f}, {} iterations\n",
             c.noise * 1e6, c.external ? "external" : "base", before.rms * 1e3, before.max * 1e3, after.rms * 1e3,
             after.max * 1e3, cal.after.rms * 1e3, cal.sigma * 1e3, cal.ident.rank, cal.ident.condition, cal.iterations);
  for (const auto& w : cal.warnings) fmt::print("warning: {}\n", w);
  EXPECT_GT(before.rms, 2e-3);
  if (c.noise == 0) {
    EXPECT_LT(after.max, 1e-8);
  } else if (c.noise == 10e-6) {
    EXPECT_LT(after.rms, 30e-6);
  } else {
    EXPECT_LT(after.rms, 100e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(Noise, Hidden,
                         ::testing::Values(Case{0, false}, Case{10e-6, false}, Case{50e-6, false}, Case{0, true},
                                           Case{10e-6, true}, Case{50e-6, true}),
                         [](const auto& info) {
                           return fmt::format("{}um_{}", static_cast<int>(info.param.noise * 1e6 + 0.5),
                                              info.param.external ? "external" : "base");
                         });

TEST(Hidden, PosesThatDoNotExciteAreWarnedAndHeld) {
  // 27 poses in a 2 cm cube: they fit, but tell little of the machine.
  std::vector<Vec3> cluster;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) cluster.emplace_back(0.01 * a, 0.01 * b, -0.9 + 0.01 * c);
  const test::HiddenMachine m = machine(false, 23);
  const MeasurementFile f = test::measure(model().robot, geometry_of(model()), m, cluster, 10e-6, 5);
  CalibrateOptions opt;
  opt.frame = FrameMode::Base;
  const Calibration cal = fit(model(), {f}, opt);
  int held = 0;
  for (const std::string& w : cal.warnings) held += w.rfind("the poses do not excite", 0) == 0;
  EXPECT_EQ(held, 18 - cal.ident.rank);
  EXPECT_GE(held, 6);
  EXPECT_LT(cal.after.rms, 30e-6);  // the cluster itself is fitted ...
  const test::WorkspaceError after = test::workspace_error(model().robot, cal.geometry, cal.frame, m, held_out());
  fmt::print("27 poses in a 2 cm cube: rank {}, {} directions held; workspace error after {:.3f} mm RMS\n", cal.ident.rank,
             held, after.rms * 1e3);
  EXPECT_GT(after.rms, 0.3e-3);  // ... but not the workspace
}

}  // namespace
