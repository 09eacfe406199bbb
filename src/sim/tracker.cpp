#include "lindelta/sim/tracker.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "lindelta/canopen/units.hpp"

namespace lindelta::sim {
namespace {

// The target counts as still below this speed, and as moving again (the next
// hold may be measured) above ten times it.
constexpr double kStillSpeed = 1e-4;  // [m/s]

}  // namespace

void validate(const TrackerConfig& c) {
  const auto bad = [](const std::string& what) { throw std::invalid_argument("simulated tracker: " + what); };
  if (!(c.noise >= 0 && c.noise <= 0.1)) bad(fmt::format("noise {} must be in [0, 0.1] m", c.noise));
  if (!c.xyz.allFinite() || c.xyz.norm() > 100) bad("frame xyz must be finite and within 100 m");
  if (!c.rpy.allFinite() || c.rpy.cwiseAbs().maxCoeff() > 10) bad("frame rpy must be finite angles [rad]");
  if (!(c.settle > 0 && c.settle <= 60)) bad(fmt::format("settle {} must be in (0, 60] s", c.settle));
}

Mat3 rpy_matrix(const Vec3& rpy) noexcept {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

Tracker::Tracker(const TrackerConfig& config, const std::array<canopen::AxisConfig, 3>& axes, double period,
                 unsigned seed, std::size_t capacity)
    : cfg_(config), axes_(axes), R_(rpy_matrix(config.rpy)), period_(period), rng_(seed) {
  validate(cfg_);
  if (!(period > 0)) throw std::invalid_argument("simulated tracker: the cycle period must be > 0");
  settle_cycles_ = std::max(1L, std::lround(cfg_.settle / period));
  rows_.reserve(capacity);
}

void Tracker::observe(const Vec3& platform, const std::array<std::int32_t, 3>& counts, bool armed) noexcept {
  const double speed = (platform - last_).norm() / period_;
  last_ = platform;
  if (speed > 10 * kStillSpeed) waiting_ = true;
  still_ = speed < kStillSpeed ? still_ + 1 : 0;
  if (!armed || !waiting_ || still_ < settle_cycles_) return;
  waiting_ = false;
  if (rows_.size() == rows_.capacity()) {
    ++missed_;
    return;
  }
  Row r;
  for (int i = 0; i < 3; ++i) {
    const canopen::AxisConfig& a = axes_[static_cast<std::size_t>(i)];
    const canopen::AxisScaling sc{a.counts_per_rev, a.pulley_radius, a.polarity, a.home_offset, a.rated_torque};
    r.d[i] = sc.to_metres(counts[static_cast<std::size_t>(i)]);
  }
  // The tracker sees the base-frame point in its own frame: Rᵀ (P − xyz).
  r.exact = R_.transpose() * (platform - cfg_.xyz);
  r.measured = r.exact;
  if (cfg_.noise > 0)
    for (int k = 0; k < 3; ++k) r.measured[k] += cfg_.noise * noise_(rng_);
  rows_.push_back(r);
}

std::string Tracker::csv() const {
  std::string out = "d1,d2,d3,x,y,z,x_exact,y_exact,z_exact,home1,home2,home3\n";
  for (const Row& r : rows_)
    out += fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n",
                       r.d[0], r.d[1], r.d[2], r.measured[0], r.measured[1], r.measured[2], r.exact[0], r.exact[1],
                       r.exact[2], axes_[0].home_offset, axes_[1].home_offset, axes_[2].home_offset);
  return out;
}

}  // namespace lindelta::sim
