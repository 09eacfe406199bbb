// A simulated measuring device (a laser tracker, a camera) that sees the
// platform centre of the simulated machine: sim.tracker in a config. Like a
// tracker's "stable point" mode it takes one measurement each time the target
// has stood still for `settle` seconds, in its own frame, with Gaussian noise,
// and pairs it with the slider positions the controller reads at that moment
// (the drives' encoder counts through the controller's axis scaling). Its
// rows are a calibration's MEAS.csv (docs/calibration.md).
// observe() runs in the control loop: noexcept, allocation-free (rows beyond
// the capacity given are counted, not stored).
#pragma once
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "lindelta/canopen/master_config.hpp"
#include "lindelta/model/types.hpp"

namespace lindelta::sim {

struct TrackerConfig {
  double noise = 0;         // [m] standard deviation of each coordinate of one measurement
  Vec3 xyz = Vec3::Zero();  // the tracker's frame in the machine's base frame: origin [m] ...
  Vec3 rpy = Vec3::Zero();  // ... and roll, pitch, yaw [rad] (URDF's convention: R = Rz(y) Ry(p) Rx(r))
  double settle = 0.2;      // [s] the target still this long before a measurement
};

// Throws std::invalid_argument naming the field.
void validate(const TrackerConfig& config);

// URDF's roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll).
Mat3 rpy_matrix(const Vec3& rpy) noexcept;

class Tracker {
 public:
  struct Row {
    Vec3 d = Vec3::Zero();         // the controller's reading [m], its home offsets applied
    Vec3 measured = Vec3::Zero();  // in the tracker's frame, with noise [m]
    Vec3 exact = Vec3::Zero();     // the same without noise (simulation only)
  };

  // `axes`: the controller's scaling (counts per revolution, pulley, polarity, home offset).
  Tracker(const TrackerConfig& config, const std::array<canopen::AxisConfig, 3>& axes, double period, unsigned seed,
          std::size_t capacity);

  // One cycle: the machine's true platform centre (its base frame) and each
  // drive's position actual; `armed` false (e.g. outside the path) measures nothing.
  void observe(const Vec3& platform, const std::array<std::int32_t, 3>& counts, bool armed) noexcept;

  const std::vector<Row>& rows() const noexcept { return rows_; }
  std::size_t missed() const noexcept { return missed_; }  // measurements beyond the capacity

  // The rows as MEAS.csv text: d1,d2,d3,x,y,z (what a calibration reads),
  // then x_exact,y_exact,z_exact and the home offsets applied, home1..home3.
  std::string csv() const;

 private:
  TrackerConfig cfg_;
  std::array<canopen::AxisConfig, 3> axes_;
  Mat3 R_;  // tracker frame → base frame
  double period_;
  long settle_cycles_;
  std::mt19937 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  std::vector<Row> rows_;
  std::size_t missed_ = 0;
  Vec3 last_ = Vec3::Constant(1e300);
  long still_ = 0;
  bool waiting_ = true;  // armed for the next stand-still
};

}  // namespace lindelta::sim
