// A campaign without the simulated drives: a hidden machine (the model's
// geometry with known errors), commanded by the model to poses P, measured by
// a device in a frame of its own with Gaussian noise.
#pragma once
#include <random>
#include <vector>

#include "lindelta/calibrate/calibrate.hpp"
#include "lindelta/calibrate/measurements.hpp"
#include "lindelta/model/data.hpp"
#include "lindelta/model/kinematics.hpp"

namespace lindelta::test {

struct HiddenMachine {
  calibrate::Geometry geometry;
  calibrate::RigidFrame device;  // device → the machine's base frame
};

// Where the machine really puts the platform (its base frame) when a model
// of geometry `model` (its home offsets) is commanded to P.
inline bool true_position(const Robot& robot, const calibrate::Geometry& model, const HiddenMachine& m, const Vec3& P,
                          Vec3& out) {
  Data data;
  if (inverse_kinematics(calibrate::with_geometry(robot, model), data, P) != Status::Ok) return false;
  return calibrate::platform(robot, m.geometry, data.d - model.home, out);
}

inline calibrate::MeasurementFile measure(const Robot& robot, const calibrate::Geometry& nominal, const HiddenMachine& m,
                                          const std::vector<Vec3>& poses, double noise, unsigned seed,
                                          const std::string& path = "synthetic.csv") {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  calibrate::MeasurementFile f;
  f.path = path;
  f.has_exact = true;
  Data data;
  int line = 2;
  for (const Vec3& P : poses) {
    inverse_kinematics(calibrate::with_geometry(robot, nominal), data, P);
    calibrate::Measurement r;
    r.rho = data.d - nominal.home;
    Vec3 truth;
    if (!calibrate::platform(robot, m.geometry, r.rho, truth)) continue;
    r.exact = m.device.inverse(truth);
    r.m = *r.exact + noise * Vec3(g(rng), g(rng), g(rng));
    r.line = line++;
    f.rows.push_back(r);
  }
  return f;
}

struct WorkspaceError {
  double rms = 0, max = 0;
};

// Commanded (in the calibrated base frame) vs the machine's true position seen
// in that frame, over poses P: `frame` maps the device into the model's base.
inline WorkspaceError workspace_error(const Robot& robot, const calibrate::Geometry& model, const calibrate::RigidFrame& frame,
                                      const HiddenMachine& m, const std::vector<Vec3>& poses) {
  WorkspaceError e;
  double sum = 0;
  int n = 0;
  for (const Vec3& P : poses) {
    Vec3 truth;
    if (!true_position(robot, model, m, P, truth)) continue;
    const double err = (frame.apply(m.device.inverse(truth)) - P).norm();
    sum += err * err;
    e.max = std::max(e.max, err);
    ++n;
  }
  e.rms = std::sqrt(sum / std::max(1, n));
  return e;
}

}  // namespace lindelta::test
