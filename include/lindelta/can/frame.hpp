// A classic CAN frame (up to 8 data bytes) as every bus in lindelta carries it,
// independent of SocketCAN's struct can_frame so tests and the in-process bus
// need no kernel headers. Error frames (SocketCAN's CAN_ERR_FLAG) keep the
// kernel's error class bits in `id` and its detail bytes in `data`; decode
// them with can::decode_error (error_frame.hpp).
#pragma once
#include <array>
#include <chrono>
#include <cstdint>

namespace lindelta::can {

// Time on a bus's monotonic clock (Bus::now()); per-cycle code passes it in.
using Nanos = std::chrono::nanoseconds;

struct Frame {
  std::uint32_t id = 0;  // 11-bit id (29-bit if `extended`); error class bits if `error`
  std::uint8_t len = 0;  // data length 0..8
  bool rtr = false;      // remote transmission request
  bool extended = false; // 29-bit identifier
  bool error = false;    // an error frame reported by the controller (never sent)
  std::array<std::uint8_t, 8> data{};
  Nanos timestamp{0};    // receive time (kernel timestamp for SocketCAN), 0 if unknown
};

// A data frame with an 11-bit id; `len` is clamped to 8.
constexpr Frame make_frame(std::uint32_t id, std::uint8_t len,
                           std::array<std::uint8_t, 8> data = {}) noexcept {
  Frame f;
  f.id = id & 0x7FFu;
  f.len = len > 8 ? 8 : len;
  f.data = data;
  return f;
}

}  // namespace lindelta::can
