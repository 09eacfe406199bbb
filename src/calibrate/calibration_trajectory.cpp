#include "lindelta/calibrate/calibration_trajectory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "lindelta/calibrate/error.hpp"
#include "lindelta/model/data.hpp"
#include "lindelta/model/kinematics.hpp"

namespace lindelta::calibrate {
namespace {

// The quintic rest-to-rest profile s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ peaks at
// ṡ = 1.875 / T and |s̈| = 5.7735 / T².
constexpr double kPeakVel = 1.875, kPeakAcc = 5.773502691896258;
constexpr double kMinMove = 0.3;  // [s]
constexpr int kLineSamples = 21;

// The shortest quintic time along the straight line a → b keeping every
// slider within `share` of the speed and acceleration limits: along the line
// ḋ = d' ṡ and d̈ = d'' ṡ² + d' s̈ with d' = J (b − a) and d'' its centripetal part.
double move_time(const Robot& robot, const Vec3& a, const Vec3& b, const MotionLimits& lim, double share) {
  Data data;
  double d1 = 0, d2 = 0;
  for (int k = 0; k < kLineSamples; ++k) {
    const Vec3 P = a + (b - a) * (static_cast<double>(k) / (kLineSamples - 1));
    const Status st = kinematics(robot, data, P, b - a, Vec3::Zero());
    if (st != Status::Ok) return -1;
    d1 = std::max(d1, data.d_dot.cwiseAbs().maxCoeff());
    d2 = std::max(d2, data.d_ddot.cwiseAbs().maxCoeff());
  }
  d1 *= 1.05;  // between the samples
  d2 *= 1.05;
  const double tv = kPeakVel * d1 / (share * lim.max_velocity);
  const double ta = std::sqrt((d2 * kPeakVel * kPeakVel + d1 * kPeakAcc) / (share * lim.max_acceleration));
  return std::max({kMinMove, tv, ta});
}

}  // namespace

CalibrationTrajectory::CalibrationTrajectory(const Robot& robot, std::vector<Vec3> poses, double hold,
                                             const MotionLimits& limits, double share)
    : poses_(std::move(poses)), hold_(hold) {
  if (poses_.empty()) throw CalibrateError("the calibration trajectory needs at least one pose");
  if (!(hold > 0) || !std::isfinite(hold)) throw CalibrateError(fmt::format("hold {} s must be > 0", hold));
  Data data;
  for (std::size_t k = 0; k < poses_.size(); ++k) {
    const Status st = inverse_kinematics(robot, data, poses_[k]);
    if (st != Status::Ok)
      throw CalibrateError(fmt::format("pose {} ({:.4f}, {:.4f}, {:.4f}) m: {}{}", k + 1, poses_[k].x(), poses_[k].y(),
                                       poses_[k].z(), to_string(st), data.chain >= 0 ? fmt::format(" (chain {})", data.chain + 1) : ""));
  }
  double t = 0;
  for (std::size_t k = 0; k < poses_.size(); ++k) {
    start_.push_back(t);
    t += hold_;
    if (k + 1 == poses_.size()) break;
    const double T = move_time(robot, poses_[k], poses_[k + 1], limits, share);
    if (T < 0)
      throw CalibrateError(fmt::format("the straight move from pose {} to pose {} leaves the workspace", k + 1, k + 2));
    start_.push_back(t);
    move_.push_back(T);
    t += T;
  }
  duration_ = t;
}

std::size_t CalibrationTrajectory::segment(double t) const noexcept {
  const auto it = std::upper_bound(start_.begin(), start_.end(), t);
  return it == start_.begin() ? 0 : static_cast<std::size_t>(it - start_.begin() - 1);
}

TrajectoryPoint CalibrationTrajectory::sample(double t) const noexcept {
  TrajectoryPoint pt;
  pt.t = t;
  pt.v.setZero();
  pt.a.setZero();
  const double tc = std::clamp(t, 0.0, duration_);
  const std::size_t s = segment(tc);
  const std::size_t k = s / 2;
  if (s % 2 == 0) {
    pt.p = poses_[k];
    return pt;
  }
  const double T = move_[k], tau = std::clamp((tc - start_[s]) / T, 0.0, 1.0);
  const double tau2 = tau * tau, tau3 = tau2 * tau;
  const double q = tau3 * (10 - 15 * tau + 6 * tau2);
  const double qd = 30 * tau2 * (1 - 2 * tau + tau2) / T;
  const double qdd = 60 * tau * (1 - 3 * tau + 2 * tau2) / (T * T);
  const Vec3 delta = poses_[k + 1] - poses_[k];
  pt.p = poses_[k] + q * delta;
  pt.v = qd * delta;
  pt.a = qdd * delta;
  return pt;
}

std::string CalibrationTrajectory::part(double t) const {
  const std::size_t s = segment(std::clamp(t, 0.0, duration_));
  const std::size_t k = s / 2;
  if (s % 2 == 1) return fmt::format("move to pose {} of {}", k + 2, poses_.size());
  return fmt::format("pose {} of {} ({:.4f}, {:.4f}, {:.4f})", k + 1, poses_.size(), poses_[k].x(), poses_[k].y(), poses_[k].z());
}

}  // namespace lindelta::calibrate
