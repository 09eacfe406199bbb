#include "lindelta/cell/warp.hpp"

#include <algorithm>

namespace lindelta::cell {

// The quintic Hermite from (s0, ṡ0, s̈0) to (s1, 0, 0) over d, in u = (t − t0)/d.
Ramp::Ramp(double t0, double duration, double sigma0, double s0, double ds0, double dds0, double target) noexcept
    : t0_(t0), d_(std::max(duration, 1e-9)), sigma0_(sigma0) {
  const double v = ds0 * d_, a = dds0 * d_ * d_, h = target - s0;
  c_[0] = s0;
  c_[1] = v;
  c_[2] = 0.5 * a;
  c_[3] = 10 * h - 6 * v - 1.5 * a;
  c_[4] = -15 * h + 8 * v + 1.5 * a;
  c_[5] = 6 * h - 3 * v - 0.5 * a;
}

double Ramp::s(double t) const noexcept {
  const double u = std::clamp((t - t0_) / d_, 0.0, 1.0);
  return c_[0] + u * (c_[1] + u * (c_[2] + u * (c_[3] + u * (c_[4] + u * c_[5]))));
}

double Ramp::ds(double t) const noexcept {
  const double u = (t - t0_) / d_;
  if (u <= 0 || u >= 1) return 0;
  return (c_[1] + u * (2 * c_[2] + u * (3 * c_[3] + u * (4 * c_[4] + u * 5 * c_[5])))) / d_;
}

double Ramp::dds(double t) const noexcept {
  const double u = (t - t0_) / d_;
  if (u <= 0 || u >= 1) return 0;
  return (2 * c_[2] + u * (6 * c_[3] + u * (12 * c_[4] + u * 20 * c_[5]))) / (d_ * d_);
}

double Ramp::sigma(double t) const noexcept {
  if (t <= t0_) return sigma0_ + c_[0] * (t - t0_);
  const double u = std::min((t - t0_) / d_, 1.0);
  const double area = u * (c_[0] + u * (c_[1] / 2 + u * (c_[2] / 3 + u * (c_[3] / 4 + u * (c_[4] / 5 + u * c_[5] / 6)))));
  const double after = t - t_end() > 0 ? (t - t_end()) * target() : 0.0;
  return sigma0_ + d_ * area + after;
}

void Warp::ramp_to(double t, double target, double duration) noexcept {
  const Ramp& r = at(t);
  const Ramp next(t, duration, r.sigma(t), r.s(t), r.ds(t), r.dds(t), target);
  prev_ = cur_;
  cur_ = next;
}

void Warp::reset(double t, double s) noexcept {
  const double at_t = sigma(t);
  prev_ = cur_;
  cur_ = Ramp(t, 1e-9, at_t, s, 0, 0, s);
}

}  // namespace lindelta::cell
