// The jog's own target: the platform follows a commanded Cartesian velocity,
// jerk-limited per axis by Ruckig's velocity interface, and brakes to rest
// inside the workspace: a command whose braking point (or the braking point
// of the motion under way) would leave rail travel or cross a singularity
// margin is replaced by zero, and one that would drive a slider faster than
// the slider limit is scaled down. noexcept, allocation-free after construction.
#pragma once
#include <ruckig/ruckig.hpp>

#include "lindelta/cell/cell_target.hpp"
#include "lindelta/model/data.hpp"

namespace lindelta::cell {

// Where a jog may go: P's IK inside rail travel and clear of the singularity margins.
bool in_jog_workspace(const Robot& robot, Data& data, const Vec3& p) noexcept;

struct CellTarget::Jog {
  Jog(const Robot& robot, const TargetConfig& config);
  void start(double t, const Vec3& p) noexcept;
  // One period on to `t` toward `velocity`; true once at rest with nothing commanded.
  bool step(double t, const Vec3& velocity) noexcept;
  TrajectoryPoint sample(double t) const noexcept;
  Vec3 position() const noexcept { return hist_[(n_ - 1) % kHist].p; }
  bool inside(const Vec3& p) noexcept;

 private:
  Vec3 limited(const Vec3& want) noexcept;
  double braking(double speed) const noexcept;
  static constexpr std::size_t kHist = 8;
  struct State {
    double t = 0;
    Vec3 p = Vec3::Zero(), v = Vec3::Zero(), a = Vec3::Zero(), j = Vec3::Zero();
  };
  const Robot& robot_;
  TargetConfig cfg_;
  Data data_;
  ruckig::Ruckig<3> otg_;
  ruckig::InputParameter<3> in_;
  ruckig::OutputParameter<3> out_;
  State hist_[kHist];
  std::size_t n_ = 0;
};

}  // namespace lindelta::cell
