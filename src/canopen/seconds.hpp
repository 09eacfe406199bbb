// Internal: seconds (config) -> the bus clock's nanoseconds.
#pragma once
#include <cmath>

#include "lindelta/can/frame.hpp"

namespace lindelta::canopen::detail {

inline can::Nanos seconds(double s) noexcept { return can::Nanos{static_cast<long long>(std::llround(s * 1e9))}; }

}  // namespace lindelta::canopen::detail
