#include "lindelta/canopen/interpolation_period.hpp"

#include <algorithm>
#include <cmath>

namespace lindelta::canopen {

double InterpolationPeriod::seconds() const noexcept { return value * std::pow(10.0, index); }

std::optional<InterpolationPeriod> interpolation_period(double period, std::int8_t index) noexcept {
  if (!(period > 0) || !std::isfinite(period)) return std::nullopt;
  const double v = period * std::pow(10.0, -index);
  const double r = std::round(v);
  if (std::fabs(v - r) > 1e-6 * std::max(1.0, v) || r < 1 || r > 255) return std::nullopt;
  return InterpolationPeriod{static_cast<std::uint8_t>(r), index};
}

std::optional<InterpolationPeriod> interpolation_period(double period) noexcept {
  for (int e = 0; e >= -6; --e)
    if (auto p = interpolation_period(period, static_cast<std::int8_t>(e))) return p;
  return std::nullopt;
}

}  // namespace lindelta::canopen
