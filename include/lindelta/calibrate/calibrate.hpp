// Geometric calibration (docs/calibration.md): the geometry of the machine as
// built, fitted to measured platform positions by Levenberg–Marquardt
// (Eigen's, MINPACK's algorithm) in the directions the poses identify.
//
// The fit moves only along the identification Jacobian's identifiable
// directions (identifiability.hpp); what the measurements cannot tell apart
// is then written by convention: the platform joints b_i as drawn, the
// along-rail part of each chain's centre into its home_offset, the rest into
// f0_i; with --frame external the robot's base frame is the one in which its
// rails lie closest to the drawing's (least squares over both ends of every
// rail's travel), and the device frame is reported in it.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "lindelta/calibrate/frame.hpp"
#include "lindelta/calibrate/geometry.hpp"
#include "lindelta/calibrate/identifiability.hpp"
#include "lindelta/calibrate/measurements.hpp"
#include "lindelta/config/load.hpp"

namespace lindelta::calibrate {

enum class FrameMode { External, Base };

struct CalibrateOptions {
  FrameMode frame = FrameMode::External;
  double tolerance = 1e-3;   // relative singular value below which a direction is not from these poses
  double max_residual = 3e-4;  // [m] RMS after the fit beyond which the measurements are refused
  double max_outlier = 1e-3;   // [m] a pose this far from the fit is refused (beyond any device's noise)
};

// One identified number: a combination the measurements determine.
struct Estimate {
  std::string name;   // "c_1x", "alpha_1", "l_1", "frame t_x"
  std::string what;   // "f0_1x + home_1·s_1x − b_1x", "rail_1 inclination", ...
  std::string unit;   // "mm", "°": the units of the three numbers below
  double nominal = 0, value = 0, stddev = 0;
};

struct Residuals {
  double rms = 0, max = 0;  // of |measured − model| per pose [m]
  int worst = -1;           // index of the worst row
};

struct Calibration {
  FrameMode mode = FrameMode::External;
  Geometry nominal, geometry;  // the calibrated geometry, written by the conventions above
  RigidFrame frame;            // device → calibrated base frame (identity for --frame base)
  RigidFrame frame_nominal;    // device → base with the drawing's geometry (fitted alone)
  Identifiability ident;
  std::vector<Estimate> estimates;  // every identified number, with its standard deviation
  Residuals before, after;          // the drawing (frame fitted alone) and the calibration
  double sigma = 0;                 // residual standard deviation per coordinate [m]
  int iterations = 0, evaluations = 0;
  std::string solver;               // how the solver ended
  std::vector<std::string> warnings;
  std::size_t poses = 0;
};

// Throws CalibrateError (one line) for measurements it cannot use.
Calibration fit(const Setup& model, const std::vector<MeasurementFile>& files, const CalibrateOptions& opt = {});

// The identified numbers of a geometry and frame (as Calibration::estimates'
// values, without σ): to compare with a known machine, after gauge() with --frame external.
std::vector<Estimate> identified_numbers(const Geometry& nominal, const Geometry& g,
                                         const std::optional<RigidFrame>& frame);

// With --frame external: the same machine and device re-expressed in the base
// frame whose rails lie closest to `nominal`'s (the convention above).
void gauge(const Geometry& nominal, const Robot& robot, Geometry& g, RigidFrame& frame);

// The conventions for what the measurements cannot tell apart: b_i =
// nominal, f0_i moves only across its rail, home_i takes the along-rail part.
Geometry split(const Geometry& nominal, const std::array<Vec3, 3>& centres, const std::array<Vec3, 3>& s, const Vec3& l);

}  // namespace lindelta::calibrate
