// Units at the CANopen edge, and only here: slider metres <-> encoder counts
// (counts per motor revolution, pulley radius r, polarity, home offset) and
// N·m <-> per-mille of the drive's rated torque 0x6076.
//   counts = polarity · (d − home_offset) / (2π r) · counts_per_rev
#pragma once
#include <cmath>
#include <cstdint>
#include <numbers>

namespace lindelta::canopen {

struct AxisScaling {
  double counts_per_rev = 0;
  double pulley_radius = 0;  // r [m]
  int polarity = 1;
  double home_offset = 0;    // [m]
  double rated_torque = 0;   // [N·m]

  double counts_per_metre() const noexcept { return counts_per_rev / (2 * std::numbers::pi * pulley_radius); }
  // Saturates to the int32 range (a NaN maps to 0).
  std::int32_t to_counts(double d) const noexcept { return saturate(polarity * (d - home_offset) * counts_per_metre()); }
  double to_metres(std::int32_t counts) const noexcept { return home_offset + polarity * double(counts) / counts_per_metre(); }
  double to_metres_per_s(std::int32_t counts_per_s) const noexcept { return polarity * double(counts_per_s) / counts_per_metre(); }
  // Motor torque (about the motor axis, sign of +d) <-> per-mille of rated torque (drive sign).
  std::int16_t to_permille(double nm) const noexcept {
    const double v = std::round(polarity * nm / rated_torque * 1000.0);
    if (!(v == v)) return 0;
    return static_cast<std::int16_t>(v > 32767 ? 32767 : v < -32768 ? -32768 : v);
  }
  double to_nm(std::int16_t permille) const noexcept { return polarity * double(permille) * rated_torque / 1000.0; }

  static std::int32_t saturate(double v) noexcept {
    v = std::round(v);
    if (!(v == v)) return 0;
    if (v > 2147483647.0) return 2147483647;
    if (v < -2147483648.0) return -2147483647 - 1;
    return static_cast<std::int32_t>(v);
  }
};

}  // namespace lindelta::canopen
