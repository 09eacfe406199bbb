// 0x60C2 interpolation time period (CiA 402): period = value · 10^index s with
// value 1..255 (sub 1, UNSIGNED8) and index (sub 2, INTEGER8). A pure
// encoding, so the master's choice is tested apart from any drive.
#pragma once
#include <cstdint>
#include <optional>

namespace lindelta::canopen {

struct InterpolationPeriod {
  std::uint8_t value = 0;
  std::int8_t index = 0;
  double seconds() const noexcept;
  friend bool operator==(const InterpolationPeriod&, const InterpolationPeriod&) = default;
};

// The coarsest unit 10^index s (index 0 down to -6) in which `period` [s] is a
// whole 1..255 (to 1e-6 relative): 1 ms -> 1 × 10^-3, 2.5 ms -> 25 × 10^-4.
// nullopt if there is none (e.g. 1/3 ms, or more than 255 s).
std::optional<InterpolationPeriod> interpolation_period(double period) noexcept;

// The same in a unit the drive fixes (0x60C2:02 read-only): nullopt if the
// period is not a whole 1..255 in 10^index s (2.5 ms in 10^-3 s).
std::optional<InterpolationPeriod> interpolation_period(double period, std::int8_t index) noexcept;

}  // namespace lindelta::canopen
