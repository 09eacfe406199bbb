// Bad measurement files are refused in one line naming the file and the row:
// a missing column, a value that is not a finite number, one pose, poses on
// one line, a file from another robot, a frame that does not fit.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "lindelta/calibrate/calibrate.hpp"
#include "lindelta/calibrate/error.hpp"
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
const Vec3 home = Vec3::Constant(0.30);

// The refusal's text (and that it is one line).
std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const CalibrateError& e) {
    const std::string w = e.what();
    EXPECT_EQ(w.find('\n'), std::string::npos) << w;
    return w;
  }
  ADD_FAILURE() << "not refused";
  return "";
}

std::string csv(const MeasurementFile& f, double scale = 1.0, const Mat3& R = Mat3::Identity()) {
  std::string s = "d1,d2,d3,x,y,z\n";
  for (const Measurement& m : f.rows) {
    const Vec3 d = m.rho + home, p = scale * (R * m.m);
    s += fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", d[0], d[1], d[2], p[0], p[1], p[2]);
  }
  return s;
}

MeasurementFile good(int n, unsigned seed = 3) {
  test::HiddenMachine m;
  m.geometry = as_built(geometry_of(model()), {}, 12);
  return test::measure(model().robot, geometry_of(model()), m, workspace_sample(model().robot, n, seed), 1e-5, 1, "meas.csv");
}

std::string fit_text(const std::string& text, FrameMode mode = FrameMode::Base) {
  return refusal([&] {
    CalibrateOptions o;
    o.frame = mode;
    fit(model(), {parse_measurements(text, "meas.csv", home)}, o);
  });
}

TEST(MeasurementFile, ReadsColumnsByNameAndHomeOffsets) {
  const MeasurementFile f = parse_measurements(
      "t, z,y,x,d3,d2,d1,home1,home2,home3\n1,-0.9,0.01,0.02,0.5,0.6,0.7,0.31,0.3,0.29\n\n2,-0.8,0,0,0.4,0.4,0.4,0.3,0.3,0.3\n",
      "m.csv", home);
  ASSERT_EQ(f.rows.size(), 2u);
  EXPECT_TRUE(f.has_home);
  EXPECT_FALSE(f.has_exact);
  EXPECT_EQ(f.rows[0].line, 2);
  EXPECT_EQ(f.rows[1].line, 4);
  EXPECT_NEAR(f.rows[0].rho[0], 0.7 - 0.31, 1e-15);  // the reading with its own home offset taken out
  EXPECT_NEAR(f.rows[0].rho[2], 0.5 - 0.29, 1e-15);
  EXPECT_EQ(f.rows[0].m, Vec3(0.02, 0.01, -0.9));
}

TEST(MeasurementFile, RefusesBadFilesNamingFileAndRow) {
  EXPECT_EQ(refusal([] { parse_measurements("d1,d2,d3,x,y\n0.5,0.5,0.5,0,0\n", "m.csv", home); }),
            "m.csv:1: no column z: the header must name d1,d2,d3,x,y,z (got 'd1,d2,d3,x,y')");
  EXPECT_EQ(refusal([] { parse_measurements("d1,d2,d3,x,y,z\n0.5,0.5,0.5,0,0,-0.9\n0.5,0.5,0.5,nan,0,-0.9\n", "m.csv", home); }),
            "m.csv:3: x is not a finite number ('nan')");
  EXPECT_EQ(refusal([] { parse_measurements("d1,d2,d3,x,y,z\n0.5,0.5,abc,0,0,-0.9\n", "m.csv", home); }),
            "m.csv:2: d3 is not a number ('abc')");
  EXPECT_EQ(refusal([] { parse_measurements("d1,d2,d3,x,y,z\n0.5,0.5,0.5,0,0\n", "m.csv", home); }),
            "m.csv:2: 5 fields, the header has 6");
  EXPECT_EQ(refusal([] { parse_measurements("d1,d2,d3,x,y,z,x\n", "m.csv", home); }), "m.csv:1: column x appears twice in the header");
  EXPECT_EQ(refusal([] { parse_measurements("d1,d2,d3,x,y,z,home1\n", "m.csv", home); }),
            "m.csv:1: columns home1, home2, home3 go together: the header has only some of them");
  EXPECT_EQ(refusal([] { parse_measurements("", "m.csv", home); }),
            "m.csv: empty: no header line (MEAS.csv starts with the header d1,d2,d3,x,y,z)");
  EXPECT_EQ(refusal([] { parse_measurements("d1,d2,d3,x,y,z\n", "m.csv", home); }), "m.csv: a header but no measured pose");
}

TEST(MeasurementFile, RefusesOnePoseAndPosesOnALine) {
  const MeasurementFile f = good(30);
  const std::string one = csv(f).substr(0, csv(f).find('\n', csv(f).find('\n') + 1) + 1);
  EXPECT_EQ(fit_text(one).rfind("meas.csv: 1 pose (from row meas.csv:2): a calibration needs at least 7", 0), 0u) << fit_text(one);
  // 20 poses along a straight line through the workspace.
  MeasurementFile line;
  line.path = "meas.csv";
  test::HiddenMachine m;
  m.geometry = geometry_of(model());
  std::vector<Vec3> P;
  for (int k = 0; k < 20; ++k) P.emplace_back(-0.1 + 0.01 * k, 0.02, -0.9 + 0.002 * k);
  line = test::measure(model().robot, geometry_of(model()), m, P, 1e-5, 2, "meas.csv");
  fmt::print("{}\n", fit_text(csv(line)));
  EXPECT_NE(fit_text(csv(line)).find("meas.csv: rows meas.csv:2 to meas.csv:21: the 20 poses lie on one line"), std::string::npos)
      << fit_text(csv(line));
}

TEST(MeasurementFile, RefusesAFileFromAnotherRobot) {
  std::string text = csv(good(30));
  // Slider positions beyond this robot's rails.
  const std::size_t row5 = [&] { std::size_t p = 0; for (int k = 0; k < 5; ++k) p = text.find('\n', p) + 1; return p; }();
  text.replace(row5, text.find(',', row5) - row5, "1.25");
  EXPECT_EQ(fit_text(text).rfind("meas.csv:6: d1 = 1.25 m is outside rail_1's travel [0.3, 0.9] m of robot 'lindelta-ref': "
                                 "a file from another robot, or the wrong --config", 0), 0u) << fit_text(text);
  // A robot with 10 % longer links: its sliders and positions do not belong together here.
  test::HiddenMachine m;
  m.geometry = geometry_of(model());
  m.geometry.l *= 1.1;
  const MeasurementFile f = test::measure(model().robot, geometry_of(model()), m, workspace_sample(model().robot, 30, 5), 1e-5, 1, "meas.csv");
  const std::string why = fit_text(csv(f), FrameMode::External);
  EXPECT_NE(why.find("no rigid frame maps the measured positions onto the model's"), std::string::npos) << why;
}

TEST(MeasurementFile, RefusesAFrameThatDoesNotFit) {
  const MeasurementFile f = good(30);
  const Mat3 R = sim::rpy_matrix(Vec3(0.1, 0.2, 1.3));
  // A tracker's frame given as the base frame.
  const std::string base = fit_text(csv(f, 1.0, R), FrameMode::Base);
  EXPECT_NE(base.find("not the robot's base frame; use --frame external"), std::string::npos) << base;
  EXPECT_NE(base.find("(a rotation and shift fit them to"), std::string::npos) << base;
  // A mirrored (left-handed) device frame.
  const Mat3 mirror = Vec3(1, -1, 1).asDiagonal();
  const std::string mirrored = fit_text(csv(f, 1.0, mirror * R), FrameMode::External);
  EXPECT_NE(mirrored.find("the device's frame is mirrored (left-handed)"), std::string::npos) << mirrored;
  // Millimetres instead of metres.
  const std::string mm = fit_text(csv(f, 1000.0), FrameMode::External);
  EXPECT_NE(mm.find("positions not in metres"), std::string::npos) << mm;
  // And the good file with the same frame is fitted.
  CalibrateOptions o;
  o.frame = FrameMode::External;
  EXPECT_NO_THROW(fit(model(), {parse_measurements(csv(f, 1.0, R), "meas.csv", home)}, o));
}

TEST(MeasurementFile, RefusesResidualsBeyondTheModel) {
  // A device whose scale is 1 % off: no geometry of this model fits it.
  const std::string why = fit_text(csv(good(30), 1.01));
  EXPECT_NE(why.find("meas.csv: the fit leaves"), std::string::npos) << why;
  EXPECT_NE(why.find("more than the 0.300 mm a measurement may: outliers, a loose platform or device, or errors beyond the "
                     "model"), std::string::npos) << why;
  // One pose 2.5 mm off: named, to re-measure or remove.
  MeasurementFile f = good(30);
  f.rows[11].m.z() += 2.5e-3;
  const std::string row = fit_text(csv(f));
  EXPECT_EQ(row.rfind("meas.csv:13: the fit leaves this pose", 0), 0u) << row;
  EXPECT_NE(row.find("re-measure or remove the row"), std::string::npos) << row;
}

TEST(MeasurementFile, WarnsOfAnOutlierWithinTheLimit) {
  MeasurementFile f = good(40);
  f.rows[7].m.x() += 2e-4;
  const Calibration c = fit(model(), {parse_measurements(csv(f), "meas.csv", home)});
  std::string all;
  for (const std::string& w : c.warnings) all += w + "\n";
  EXPECT_NE(all.find("meas.csv:9: residual"), std::string::npos) << all;
  EXPECT_NE(all.find("an outlier"), std::string::npos) << all;
}

}  // namespace
