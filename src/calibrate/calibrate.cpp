#include "lindelta/calibrate/calibrate.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <unsupported/Eigen/LevenbergMarquardt>
#include <algorithm>
#include <cmath>

#include "lindelta/calibrate/error.hpp"
#include "lindelta/calibrate/error_model.hpp"
#include "lindelta/model/data.hpp"
#include "lindelta/model/kinematics.hpp"
#include "solve.hpp"

namespace lindelta::calibrate {
namespace {

constexpr int kMinPoses = 7;            // 18 identifiable numbers, 3 equations a pose
constexpr int kFewPoses = 20;           // below: warn
constexpr double kLine = 5e-4;          // [m] poses closer than this to one line are colinear
constexpr double kFrameMiss = 0.02;     // [m] RMS no frame should leave with the drawing's geometry
constexpr double kTravelSlack = 1e-3;   // [m] a reading this far outside the travel is another robot's
constexpr double kWeakLength = 5e-5, kWeakAngle = 5e-3;  // [m], [°]: σ beyond these is warned about

std::vector<Measurement> gather(const std::vector<MeasurementFile>& files) {
  std::vector<Measurement> rows;
  for (std::size_t f = 0; f < files.size(); ++f)
    for (Measurement m : files[f].rows) {
      m.file = static_cast<int>(f);
      rows.push_back(m);
    }
  return rows;
}

std::string names(const std::vector<MeasurementFile>& files) {
  std::string s;
  for (const MeasurementFile& f : files) s += (s.empty() ? "" : ", ") + f.path;
  return s;
}

// One pose, or poses on one line, cannot identify a geometry.
void check_spread(const std::vector<MeasurementFile>& files, const std::vector<Measurement>& rows) {
  const Measurement& first = rows.front();
  if (static_cast<int>(rows.size()) < kMinPoses)
    throw CalibrateError(fmt::format("{}: {} pose{} (from row {}): a calibration needs at least {} (18 identifiable "
                                     "numbers, 3 per pose), better 30 or more spread over the workspace",
                                     names(files), rows.size(), rows.size() == 1 ? "" : "s", where(files, first),
                                     kMinPoses));
  Eigen::MatrixXd X(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t k = 0; k < rows.size(); ++k) X.row(static_cast<Eigen::Index>(k)) = rows[k].m.transpose();
  X.rowwise() -= X.colwise().mean();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(X);
  const double off_line = svd.singularValues()[1] / std::sqrt(static_cast<double>(rows.size()));
  if (off_line < kLine)
    throw CalibrateError(fmt::format("{}: rows {} to {}: the {} poses lie on one line (within {:.3f} mm): they cannot "
                                     "identify the geometry; measure poses spread over the workspace",
                                     names(files), where(files, first), where(files, rows.back()), rows.size(), off_line * 1e3));
}

// Readings outside the rails, or for which the drawing has no pose, are another robot's.
void check_readings(const Robot& robot, const Geometry& g, const std::vector<MeasurementFile>& files,
                    const std::vector<Measurement>& rows) {
  for (const Measurement& m : rows) {
    const Vec3 d = m.rho + g.home;
    for (int i = 0; i < 3; ++i) {
      const Chain& ch = robot.chain[static_cast<std::size_t>(i)];
      if (d[i] < ch.d_min - kTravelSlack || d[i] > ch.d_max + kTravelSlack)
        throw CalibrateError(fmt::format("{}: d{} = {:.6g} m is outside rail_{}'s travel [{:.6g}, {:.6g}] m of robot '{}': "
                                         "a file from another robot, or the wrong --config",
                                         where(files, m), i + 1, d[i], i + 1, ch.d_min, ch.d_max, robot.name));
    }
    Vec3 P;
    if (!platform(robot, g, m.rho, P))
      throw CalibrateError(fmt::format("{}: the slider positions ({:.6g}, {:.6g}, {:.6g}) m have no platform pose for robot "
                                       "'{}': a file from another robot, or the wrong --config",
                                       where(files, m), d[0], d[1], d[2], robot.name));
  }
}

Residuals stats(const Eigen::VectorXd& r) {
  Residuals s;
  const auto n = r.size() / 3;
  double sum = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double e = r.segment<3>(3 * k).norm();
    sum += e * e;
    if (e > s.max) s.max = e, s.worst = static_cast<int>(k);
  }
  s.rms = n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0;
  return s;
}

// The device frame from the drawing's geometry: identity for --frame base
// (where the positions must then already be), else the best rigid fit.
RigidFrame initial_frame(const Robot& robot, const Geometry& g, const std::vector<MeasurementFile>& files,
                         const std::vector<Measurement>& rows, FrameMode mode) {
  std::vector<Vec3> model, measured;
  for (const Measurement& m : rows) {
    Vec3 P;
    platform(robot, g, m.rho, P);
    model.push_back(P);
    measured.push_back(m.m);
  }
  bool mirrored = false;
  const RigidFrame fit = fit_rigid(measured, model, &mirrored);
  const RigidFrame f = mode == FrameMode::Base ? RigidFrame{} : fit;
  double sum = 0, worst = 0, fit_sum = 0;
  std::size_t wk = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double e = (f.apply(measured[k]) - model[k]).norm();
    sum += e * e;
    fit_sum += (fit.apply(measured[k]) - model[k]).squaredNorm();
    if (e > worst) worst = e, wk = k;
  }
  const double rms = std::sqrt(sum / static_cast<double>(rows.size())), fit_rms = std::sqrt(fit_sum / static_cast<double>(rows.size()));
  if (rms <= kFrameMiss) return f;
  if (mode == FrameMode::Base)
    throw CalibrateError(fmt::format("{}: the measured positions are {:.1f} mm RMS from where the model puts the platform "
                                     "(worst {:.1f} mm, {}){}: not the robot's base frame; use --frame external",
                                     names(files), rms * 1e3, worst * 1e3, where(files, rows[wk]),
                                     fit_rms <= kFrameMiss ? fmt::format(" (a rotation and shift fit them to {:.2f} mm)", fit_rms * 1e3) : ""));
  throw CalibrateError(fmt::format("{}: no rigid frame maps the measured positions onto the model's: {:.1f} mm RMS after the "
                                   "best rotation and shift (worst {:.1f} mm, {}){}", names(files), rms * 1e3, worst * 1e3,
                                   where(files, rows[wk]),
                                   mirrored ? ": the device's frame is mirrored (left-handed)"
                                            : ": positions not in metres, rows from another robot, or a device that moved"));
}

}  // namespace

Geometry split(const Geometry& nominal, const std::array<Vec3, 3>& centres, const std::array<Vec3, 3>& s, const Vec3& l) {
  Geometry g = nominal;
  for (std::size_t i = 0; i < 3; ++i) {
    const int k = static_cast<int>(i);
    const Vec3 si = s[i].normalized();
    const Vec3 q = centres[i] + nominal.b[i];  // f0_i + home_i s_i
    g.s[i] = si;
    g.home[k] = (q - nominal.f0[i]).dot(si);
    g.f0[i] = q - g.home[k] * si;
  }
  g.l = l;
  return g;
}

void gauge(const Geometry& nominal, const Robot& robot, Geometry& g, RigidFrame& frame) {
  // Both ends of every rail's travel, as the same encoder readings see them.
  std::vector<Vec3> from, to;
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[static_cast<std::size_t>(i)];
    for (const double d : {ch.d_min, ch.d_max}) {
      const double rho = d - nominal.home[i];
      from.push_back(centre(g, i) + rho * g.s[static_cast<std::size_t>(i)]);
      to.push_back(centre(nominal, i) + rho * nominal.s[static_cast<std::size_t>(i)]);
    }
  }
  const RigidFrame T = fit_rigid(from, to);
  for (std::size_t i = 0; i < 3; ++i) {
    g.f0[i] = T.apply(g.f0[i]);
    g.s[i] = T.R * g.s[i];
    g.b[i] = T.R * g.b[i];  // the platform turns with the base (it only translates)
  }
  frame.R = T.R * frame.R;
  frame.t = T.R * frame.t + T.t;
}

std::vector<Estimate> identified_numbers(const Geometry& nominal, const Geometry& g, const std::optional<RigidFrame>& frame) {
  std::vector<Estimate> out;
  constexpr double deg = 180.0 / M_PI;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const int n = i + 1;
    const Vec3 c0 = centre(nominal, i), c = centre(g, i);
    for (int a = 0; a < 3; ++a) {
      const char ax = "xyz"[a];
      out.push_back({fmt::format("c_{}{}", n, ax), fmt::format("f0_{0}{1} + home_{0}·s_{0}{1} − b_{0}{1}", n, ax), "mm",
                     c0[a] * 1e3, c[a] * 1e3, 0});
    }
    out.push_back({fmt::format("alpha_{}", n), fmt::format("rail_{} inclination below the horizontal", n), "°",
                   inclination(nominal.s[k]) * deg, inclination(g.s[k]) * deg, 0});
    out.push_back({fmt::format("phi_{}", n), fmt::format("rail_{} azimuth", n), "°", azimuth(nominal.s[k]) * deg,
                   azimuth(g.s[k]) * deg, 0});
    out.push_back({fmt::format("l_{}", n), fmt::format("link_{} length", n), "mm", nominal.l[i] * 1e3, g.l[i] * 1e3, 0});
  }
  if (frame) {
    const Vec3 rpy = rpy_of(frame->R);
    for (int a = 0; a < 3; ++a)
      out.push_back({fmt::format("frame_{}", "xyz"[a]), fmt::format("device origin {} in the base frame", "xyz"[a]), "mm",
                     0, frame->t[a] * 1e3, 0});
    const char* rot[3] = {"roll", "pitch", "yaw"};
    for (int a = 0; a < 3; ++a)
      out.push_back({fmt::format("frame_{}", rot[a]), fmt::format("device {} (URDF rpy)", rot[a]), "°", 0, rpy[a] * deg, 0});
  }
  return out;
}

namespace {

// θ → the geometry and frame as written: gauge-fixed (--frame external) and split by the conventions.
std::pair<Geometry, RigidFrame> finalize(const ErrorModel& model, const Eigen::VectorXd& theta, FrameMode mode) {
  Geometry g = model.geometry(theta);
  RigidFrame f = mode == FrameMode::External ? model.frame(theta) : RigidFrame{};
  if (mode == FrameMode::External) gauge(model.nominal, model.robot, g, f);
  std::array<Vec3, 3> c;
  for (int i = 0; i < 3; ++i) c[static_cast<std::size_t>(i)] = centre(g, i);
  return {split(model.nominal, c, g.s, g.l), f};
}

std::vector<Estimate> numbers_at(const ErrorModel& model, const Eigen::MatrixXd& B, const Eigen::VectorXd& z, FrameMode mode) {
  const auto [g, f] = finalize(model, B * z, mode);
  return identified_numbers(model.nominal, g, mode == FrameMode::External ? std::optional<RigidFrame>(f) : std::nullopt);
}

// σ of every identified number: Cov_z = s² (J_zᵀ J_z)⁻¹ carried through the
// conventions by central differences.
void standard_deviations(const ErrorModel& model, const std::vector<Measurement>& rows, const Eigen::MatrixXd& B,
                         const Eigen::VectorXd& z, FrameMode mode, double s2, std::vector<Estimate>& est) {
  const Eigen::MatrixXd Jz = detail::fit_jacobian(model, rows, B, z);
  const auto r = Jz.cols();
  if (r == 0) return;
  const Eigen::MatrixXd cov = s2 * (Jz.transpose() * Jz).ldlt().solve(Eigen::MatrixXd::Identity(r, r));
  Eigen::MatrixXd G(static_cast<Eigen::Index>(est.size()), r);
  constexpr double h = 1e-4;  // z is in millimetres or milliradians
  for (Eigen::Index j = 0; j < r; ++j) {
    Eigen::VectorXd zp = z, zm = z;
    zp[j] += h;
    zm[j] -= h;
    const std::vector<Estimate> p = numbers_at(model, B, zp, mode), m = numbers_at(model, B, zm, mode);
    for (std::size_t q = 0; q < est.size(); ++q) {
      // An azimuth near ±180° wraps: differences of angles are taken on the circle.
      const double diff = p[q].unit == "°" ? std::remainder(p[q].value - m[q].value, 360.0) : p[q].value - m[q].value;
      G(static_cast<Eigen::Index>(q), j) = diff / (2 * h);
    }
  }
  const Eigen::VectorXd var = (G * cov * G.transpose()).diagonal();
  for (std::size_t q = 0; q < est.size(); ++q) est[q].stddev = std::sqrt(std::max(0.0, var[static_cast<Eigen::Index>(q)]));
}

void warn(Calibration& c, const std::vector<MeasurementFile>& files, const std::vector<Measurement>& rows,
          const Eigen::VectorXd& r) {
  for (const std::string& d : c.ident.not_excited)
    c.warnings.push_back(fmt::format("the poses do not excite {}: held at the drawing's values; measure poses spread over "
                                     "the workspace (lindelta_ctrl calibrate --poses N)", d));
  std::string weak;
  for (const Estimate& e : c.estimates) {
    const double limit = e.unit == "°" ? kWeakAngle : kWeakLength * 1e3;
    if (e.stddev > limit) weak += fmt::format("{}{} ± {:.3g} {}", weak.empty() ? "" : ", ", e.name, e.stddev, e.unit);
  }
  if (!weak.empty()) c.warnings.push_back("poorly determined by these poses: " + weak);
  if (static_cast<int>(c.poses) < kFewPoses)
    c.warnings.push_back(fmt::format("only {} poses: the standard deviations rest on few redundant equations; 30 or more "
                                     "are better", c.poses));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double e = r.segment<3>(static_cast<Eigen::Index>(3 * k)).norm();
    if (e > 5 * c.after.rms && e > 5e-5)
      c.warnings.push_back(fmt::format("{}: residual {:.3f} mm is {:.1f} times the RMS: an outlier (the target moved, a "
                                       "bumped device)?", where(files, rows[k]), e * 1e3, e / c.after.rms));
  }
}

}  // namespace

namespace {

// The conventions change nothing the measurements see: the written geometry
// and frame must give the fit's residuals.
void check_conventions(const Robot& robot, const Calibration& c, const std::vector<MeasurementFile>& files,
                       const std::vector<Measurement>& rows, const Eigen::VectorXd& r) {
  for (std::size_t k = 0; k < rows.size(); ++k) {
    Vec3 P;
    if (!platform(robot, c.geometry, rows[k].rho, P))
      throw CalibrateError(fmt::format("{}: the calibrated geometry has no platform pose for this row", where(files, rows[k])));
    // The base frame may have turned (--frame external): the residual turns with it.
    const double e = (P - c.frame.apply(rows[k].m)).norm() - r.segment<3>(static_cast<Eigen::Index>(3 * k)).norm();
    if (std::abs(e) > 1e-9)
      throw std::logic_error(fmt::format("calibrate: the written geometry moves {} by {:.3g} m", where(files, rows[k]), e));
  }
}

// The drawing's geometry with the device frame fitted alone (--frame external).
ErrorModel drawing(const Robot& robot, const Geometry& nominal, const std::vector<MeasurementFile>& files,
                   const std::vector<Measurement>& rows, FrameMode mode) {
  ErrorModel model(robot, nominal, initial_frame(robot, nominal, files, rows, mode));
  if (mode == FrameMode::External) {
    Eigen::MatrixXd Bf = Eigen::MatrixXd::Zero(kParams, kFrameParams);
    Bf.bottomRows(kFrameParams) = 1e-3 * Eigen::MatrixXd::Identity(kFrameParams, kFrameParams);
    model.frame0 = model.frame(detail::least_squares(model, rows, Bf).theta);
  }
  return model;
}

}  // namespace

namespace {

// A pose far off alone is named (re-measure it); a fit far off everywhere is
// the measurements or the machine beyond the model.
void check_residuals(const Calibration& c, const std::vector<MeasurementFile>& files, const std::vector<Measurement>& rows,
                     const CalibrateOptions& opt) {
  const std::string worst = where(files, rows[static_cast<std::size_t>(c.after.worst)]);
  const bool isolated = c.after.max > 4 * c.after.rms;
  if (c.after.max > opt.max_outlier && (isolated || c.after.rms <= opt.max_residual))
    throw CalibrateError(fmt::format("{}: the fit leaves this pose {:.3f} mm off ({:.1f} times the RMS of {:.3f} mm), more "
                                     "than the {:.3f} mm a measurement may: re-measure or remove the row",
                                     worst, c.after.max * 1e3, c.after.max / c.after.rms, c.after.rms * 1e3,
                                     opt.max_outlier * 1e3));
  if (c.after.rms > opt.max_residual)
    throw CalibrateError(fmt::format("{}: the fit leaves {:.3f} mm RMS (worst {:.3f} mm, {}), more than the {:.3f} mm a "
                                     "measurement may: outliers, a loose platform or device, or errors beyond the model",
                                     names(files), c.after.rms * 1e3, c.after.max * 1e3, worst, opt.max_residual * 1e3));
}

}  // namespace

Calibration fit(const Setup& setup, const std::vector<MeasurementFile>& files, const CalibrateOptions& opt) {
  if (files.empty()) throw CalibrateError("no measurement file given");
  const Robot& robot = setup.robot;
  Calibration c;
  c.mode = opt.frame;
  c.nominal = geometry_of(setup);
  const std::vector<Measurement> rows = gather(files);
  c.poses = rows.size();
  check_spread(files, rows);
  check_readings(robot, c.nominal, files, rows);
  const bool ext = opt.frame == FrameMode::External;
  const int n = ext ? kParams : kGeometryParams;

  const ErrorModel model = drawing(robot, c.nominal, files, rows, opt.frame);
  c.frame_nominal = model.frame0;
  Eigen::VectorXd r0;
  residuals(model, Eigen::VectorXd::Zero(n), rows, r0);
  c.before = stats(r0);
  // Identifiability is the poses' own: the Jacobian where the drawing puts
  // them (at the measurements the rigid motions would turn the residuals, not
  // leave them be, and blur which directions are unseen).
  std::vector<Vec3> at;
  for (const Measurement& m : rows) {
    Vec3 P;
    platform(robot, c.nominal, m.rho, P);
    at.push_back(P);
  }
  c.ident = analyse(model, design_jacobian(model, at, ext), ext, opt.tolerance);

  const Eigen::MatrixXd B = c.ident.basis.topRows(n);
  const detail::Solution sol = detail::least_squares(model, rows, B);
  c.iterations = sol.iterations;
  c.evaluations = sol.evaluations;
  c.solver = sol.status;
  if (!sol.converged) throw CalibrateError(fmt::format("{}: the fit did not converge: {}", names(files), sol.status));
  Eigen::VectorXd r;
  if (const int bad = residuals(model, sol.theta, rows, r); bad >= 0)
    throw CalibrateError(fmt::format("{}: the fitted geometry has no platform pose for this row", where(files, rows[static_cast<std::size_t>(bad)])));
  c.after = stats(r);
  const double dof = std::max(1.0, static_cast<double>(r.size() - c.ident.rank));
  c.sigma = std::sqrt(r.squaredNorm() / dof);
  check_residuals(c, files, rows, opt);
  std::tie(c.geometry, c.frame) = finalize(model, sol.theta, opt.frame);
  check_conventions(robot, c, files, rows, r);
  c.estimates = identified_numbers(c.nominal, c.geometry, ext ? std::optional<RigidFrame>(c.frame) : std::nullopt);
  standard_deviations(model, rows, B, sol.z, opt.frame, c.sigma * c.sigma, c.estimates);
  warn(c, files, rows, r);
  return c;
}

}  // namespace lindelta::calibrate
