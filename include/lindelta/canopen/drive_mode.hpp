// The CiA 402 cyclic synchronous modes lindelta drives in.
#pragma once
#include <cstdint>

namespace lindelta::canopen {

enum class DriveMode : std::uint8_t { Csp, Cst };  // 0x6060 values 8 and 10

constexpr std::int8_t mode_value(DriveMode m) noexcept { return m == DriveMode::Csp ? 8 : 10; }
constexpr const char* to_string(DriveMode m) noexcept { return m == DriveMode::Csp ? "csp" : "cst"; }

}  // namespace lindelta::canopen
