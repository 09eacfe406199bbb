#include "jog.hpp"

#include <algorithm>
#include <cmath>

#include "lindelta/model/kinematics.hpp"

namespace lindelta::cell {

CellTarget::Jog::Jog(const Robot& robot, const TargetConfig& config) : robot_(robot), cfg_(config), otg_(config.period) {
  in_.control_interface = ruckig::ControlInterface::Velocity;
  for (std::size_t i = 0; i < 3; ++i) {
    in_.max_velocity[i] = 10.0;
    in_.max_acceleration[i] = cfg_.jog_acceleration;
    in_.max_jerk[i] = cfg_.jog_jerk;
  }
}

void CellTarget::Jog::start(double t, const Vec3& p) noexcept {
  for (std::size_t i = 0; i < 3; ++i) {
    in_.current_position[i] = p[static_cast<Eigen::Index>(i)];
    in_.current_velocity[i] = in_.current_acceleration[i] = in_.target_velocity[i] = in_.target_acceleration[i] = 0;
  }
  otg_.reset();
  n_ = 0;
  hist_[n_++ % kHist] = State{t, p};
}

bool in_jog_workspace(const Robot& robot, Data& data, const Vec3& p) noexcept {
  return inverse_kinematics(robot, data, p) == Status::Ok && jacobian(robot, data) == Status::Ok;
}

bool CellTarget::Jog::inside(const Vec3& p) noexcept { return in_jog_workspace(robot_, data_, p); }

// How far the platform runs on at `speed` before it stands: the braking of a
// jerk-limited axis, one more period, and 2 mm.
double CellTarget::Jog::braking(double speed) const noexcept {
  const double a = cfg_.jog_acceleration, j = cfg_.jog_jerk;
  return speed * speed / (2 * a) + speed * (a / j + cfg_.period) + 0.002;
}

Vec3 CellTarget::Jog::limited(const Vec3& want) noexcept {
  const State& s = hist_[(n_ - 1) % kHist];
  const double vw = want.norm(), vn = s.v.norm();
  if (vw > 0 && !inside(s.p + want / vw * braking(std::max(vw, vn)))) return Vec3::Zero();
  if (vn > 1e-6 && !inside(s.p + s.v / vn * braking(vn))) return Vec3::Zero();
  if (vw == 0 || !inside(s.p) || velocity(robot_, data_, want) != Status::Ok) return vw == 0 ? want : Vec3::Zero();
  const double fastest = data_.d_dot.cwiseAbs().maxCoeff();
  const double allowed = 0.9 * cfg_.slider_velocity;
  return fastest > allowed ? Vec3(want * (allowed / fastest)) : want;
}

bool CellTarget::Jog::step(double t, const Vec3& velocity) noexcept {
  const Vec3 v = limited(velocity);
  for (std::size_t i = 0; i < 3; ++i) in_.target_velocity[i] = v[static_cast<Eigen::Index>(i)];
  const ruckig::Result r = otg_.update(in_, out_);
  State s;
  s.t = t;
  if (r == ruckig::Result::Working || r == ruckig::Result::Finished) {
    for (std::size_t i = 0; i < 3; ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      s.p[k] = out_.new_position[i];
      s.v[k] = out_.new_velocity[i];
      s.a[k] = out_.new_acceleration[i];
    }
    out_.pass_to_input(in_);
  } else {  // never seen: hold where it is rather than follow a bad profile
    s.p = hist_[(n_ - 1) % kHist].p;
  }
  State& before = hist_[(n_ - 1) % kHist];
  const double dt = t - before.t;
  before.j = dt > 0 ? Vec3((s.a - before.a) / dt) : Vec3::Zero();
  hist_[n_++ % kHist] = s;
  return v.isZero() && s.v.norm() < 1e-6 && s.a.norm() < 1e-4;
}

// Between two steps the jerk is taken constant (Ruckig's own is piecewise
// constant within the period); before the oldest step kept, the oldest state.
TrajectoryPoint CellTarget::Jog::sample(double t) const noexcept {
  const std::size_t kept = std::min(n_, kHist);
  std::size_t k = n_ - 1;
  for (std::size_t back = 0; back + 1 < kept && hist_[k % kHist].t > t; ++back) --k;
  const State& s = hist_[k % kHist];
  const double dt = std::max(0.0, t - s.t);
  const Vec3 j = k + 1 < n_ ? s.j : Vec3::Zero();
  TrajectoryPoint pt;
  pt.p = s.p + s.v * dt + s.a * (dt * dt / 2) + j * (dt * dt * dt / 6);
  pt.v = s.v + s.a * dt + j * (dt * dt / 2);
  pt.a = s.a + j * dt;
  return pt;
}

}  // namespace lindelta::cell
