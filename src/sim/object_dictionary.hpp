// The simulated drive's object dictionary: entries with their CiA 301 access
// (read-only, read-write, const), size and PDO mappability, and the copy of
// their values an NMT reset restores. Storage and the generic write rules
// only; what a write means to the drive is the drive's (drive.cpp).
#pragma once
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "lindelta/canopen/pdo.hpp"

namespace lindelta::sim::detail {

enum class Access : std::uint8_t { Ro, Rw, Const };

struct Entry {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t size = 0;  // bytes; 0 = variable length (string, domain) up to 32
  Access access = Access::Rw;
  bool mappable = false;
  std::uint8_t len = 0;  // bytes held
  std::array<std::uint8_t, 32> data{};

  std::uint32_t u32() const noexcept { return canopen::get_le(data.data(), std::min<int>(len, 4)); }
  std::int32_t s32() const noexcept {
    const std::uint32_t v = u32();
    if (len == 1) return static_cast<std::int8_t>(v);
    if (len == 2) return static_cast<std::int16_t>(v);
    return static_cast<std::int32_t>(v);
  }
  void set(std::uint32_t v) noexcept { canopen::put_le(data.data(), v, len); }
};

class ObjectDictionary {
 public:
  // Set-up (allocates).
  void add(std::uint16_t index, std::uint8_t sub, std::uint8_t size, Access a, std::uint32_t value,
           bool mappable = false);
  void add_string(std::uint16_t index, std::uint8_t sub, Access a, const char* text);
  void add_domain(std::uint16_t index, std::uint8_t sub);  // empty, read-write, up to 32 bytes
  void freeze();  // the values now held become the defaults a reset restores

  // After set-up: noexcept, no allocation (entries never move).
  Entry* find(std::uint16_t index, std::uint8_t sub) noexcept;
  const Entry* find(std::uint16_t index, std::uint8_t sub) const noexcept;
  std::uint32_t u32(std::uint16_t index, std::uint8_t sub) const noexcept;  // 0 if absent
  // The abort code for an index:sub that find() did not find.
  std::uint32_t missing(std::uint16_t index) const noexcept;
  // Exists, writable, and `n` bytes fit: 0, or the abort code.
  std::uint32_t check_write(std::uint16_t index, std::uint8_t sub, std::size_t n, Entry*& out) noexcept;
  static void store(Entry& e, const std::uint8_t* data, std::size_t n) noexcept;
  // NMT reset: communication (0x1000-0x1FFF) or every entry to its default.
  void restore(bool communication_only) noexcept;

 private:
  std::vector<Entry> entries_, defaults_;
};

}  // namespace lindelta::sim::detail
