// Emergency messages (CiA 301 §7.2.7): error code, error register and five
// manufacturer bytes, with text for the common CiA 301 / CiA 402 error codes.
#pragma once
#include <array>
#include <cstdint>

#include "lindelta/can/frame.hpp"

namespace lindelta::canopen {

struct Emcy {
  std::uint16_t code = 0;       // 0x0000 = error reset / no error
  std::uint8_t register_ = 0;   // 0x1001
  std::array<std::uint8_t, 5> vendor{};
};

// False if the frame is too short to be an EMCY (needs 8 bytes, a few drives send fewer: 3 are accepted).
bool decode_emcy(const can::Frame& f, Emcy& out) noexcept;
can::Frame encode_emcy(std::uint8_t node, const Emcy& e) noexcept;

// Text for an error code, most specific first ("over-current", "DC link over-voltage", ...),
// falling back to the code's class ("current", "voltage", ...).
const char* describe_emcy(std::uint16_t code) noexcept;

}  // namespace lindelta::canopen
