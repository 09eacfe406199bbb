// Process data objects: what a PDO carries (its mapping), the default mapping
// lindelta configures for CSP and CST (one 8-byte RPDO and one 8-byte TPDO per
// drive, docs/canopen.md's bus budget), and little-endian packing of mapped values.
#pragma once
#include <array>
#include <cstdint>

#include "lindelta/canopen/drive_mode.hpp"

namespace lindelta::canopen {

struct PdoEntry {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t bits = 0;  // 8, 16 or 32
  // The value of a mapping entry object (0x16xx / 0x1Axx sub 1..8).
  constexpr std::uint32_t encoded() const noexcept {
    return std::uint32_t(index) << 16 | std::uint32_t(sub) << 8 | bits;
  }
  static constexpr PdoEntry decode(std::uint32_t v) noexcept {
    return {static_cast<std::uint16_t>(v >> 16), static_cast<std::uint8_t>(v >> 8), static_cast<std::uint8_t>(v)};
  }
  friend constexpr bool operator==(const PdoEntry&, const PdoEntry&) = default;
};

struct PdoMapping {
  std::array<PdoEntry, 8> entry{};
  std::uint8_t count = 0;
  constexpr int bytes() const noexcept {
    int b = 0;
    for (int i = 0; i < count; ++i) b += entry[i].bits;
    return b / 8;
  }
};

// RPDO1: controlword + target position + torque offset (CSP) or controlword + target torque (CST).
PdoMapping default_rpdo(DriveMode mode) noexcept;
// TPDO1: statusword + position actual + torque actual.
PdoMapping default_tpdo() noexcept;
// TPDO2 (optional, only when the bus budget allows): velocity actual.
PdoMapping velocity_tpdo() noexcept;

// Little-endian field access in a PDO payload.
inline void put_le(std::uint8_t* p, std::uint32_t v, int bytes) noexcept {
  for (int i = 0; i < bytes; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline std::uint32_t get_le(const std::uint8_t* p, int bytes) noexcept {
  std::uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= std::uint32_t(p[i]) << (8 * i);
  return v;
}

}  // namespace lindelta::canopen
