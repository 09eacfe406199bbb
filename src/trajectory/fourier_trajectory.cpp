#include "lindelta/trajectory/fourier_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lindelta {

TrajectoryPoint FourierTrajectory::sample(double t_in) const noexcept {
  const double t = std::clamp(t_in, 0.0, T);
  const double w = 2.0 * std::numbers::pi / period;
  TrajectoryPoint pt;
  pt.t = t_in;
  pt.p = centre;
  for (int k = 1; k <= harmonics; ++k) {
    const double wk = w * k, s = std::sin(wk * t), c = std::cos(wk * t);
    const Vec3& ak = a[static_cast<std::size_t>(k - 1)];
    const Vec3& bk = b[static_cast<std::size_t>(k - 1)];
    pt.p += ak * s + bk * (c - 1.0);
    pt.v += wk * (ak * c - bk * s);
    pt.a -= wk * wk * (ak * s + bk * c);
  }
  return pt;
}

void with_rest_start(FourierTrajectory& f) noexcept {
  // v(0) = ω Σ k a_k = 0 and a(0) = −ω² Σ k² b_k = 0, solved for the first harmonic.
  if (f.harmonics < 1) return;
  Vec3 sa = Vec3::Zero(), sb = Vec3::Zero();
  for (int k = 2; k <= f.harmonics; ++k) {
    sa += k * f.a[static_cast<std::size_t>(k - 1)];
    sb += k * k * f.b[static_cast<std::size_t>(k - 1)];
  }
  f.a[0] = -sa;
  f.b[0] = -sb;
}

}  // namespace lindelta
