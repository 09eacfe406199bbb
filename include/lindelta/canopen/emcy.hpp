// Emergency messages (CiA 301 §7.2.7): error code, error register and five
// manufacturer bytes; the error register's bits and the error code's class
// decoded; which EMCYs stop a run (EmcyPolicy); text for the common CiA 301 /
// CiA 402 error codes.
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include "lindelta/can/frame.hpp"

namespace lindelta::canopen {

struct Emcy {
  std::uint16_t code = 0;       // 0x0000 = error reset / no error
  std::uint8_t register_ = 0;   // 0x1001
  std::array<std::uint8_t, 5> vendor{};
};

// Error register (0x1001) bits.
namespace error_register {
constexpr std::uint8_t generic = 0x01;  // set with any error (CiA 301: mandatory)
constexpr std::uint8_t current = 0x02;
constexpr std::uint8_t voltage = 0x04;
constexpr std::uint8_t temperature = 0x08;
constexpr std::uint8_t communication = 0x10;
constexpr std::uint8_t device_profile = 0x20;
constexpr std::uint8_t manufacturer = 0x80;
}  // namespace error_register

// The class of an error code (CiA 301 table 21), by its high nibble; 81xx, 82xx
// and FFxx by their high byte.
enum class EmcyClass : std::uint8_t {
  ErrorReset,           // 00xx: error reset or no error
  Generic,              // 1xxx
  Current,              // 2xxx
  Voltage,              // 3xxx
  Temperature,          // 4xxx
  DeviceHardware,       // 5xxx
  DeviceSoftware,       // 6xxx
  AdditionalModules,    // 7xxx (CiA 402: motor, sensors)
  Monitoring,           // 8xxx but 81xx, 82xx (CiA 402: 84xx velocity, 85xx position, 86xx following)
  Communication,        // 81xx
  Protocol,             // 82xx
  External,             // 9xxx
  AdditionalFunctions,  // Fxxx but FFxx
  DeviceSpecific,       // FFxx
  Unknown,              // 01xx-0Fxx, Axxx-Exxx
};
constexpr int emcy_class_count = 15;
EmcyClass emcy_class(std::uint16_t code) noexcept;
const char* to_string(EmcyClass c) noexcept;
// "generic, current" for 0x03; "none" for 0.
std::string describe_error_register(std::uint8_t reg);

// Which EMCYs stop a run. One stops it if its error register has a bit of
// `stop_register_bits`, or its class is in `stop_classes`, or it comes from a
// drive whose statusword shows Fault; any other is a warning (recorded, not
// fatal). Error reset (0x0000) never stops it.
struct EmcyPolicy {
  std::uint8_t stop_register_bits = error_register::generic;
  std::uint32_t stop_classes = 0;  // bit 1 << EmcyClass
  static constexpr std::uint32_t bit(EmcyClass c) noexcept { return 1u << static_cast<unsigned>(c); }
};
bool emcy_stops(const EmcyPolicy& p, const Emcy& e, bool drive_in_fault) noexcept;

// False if the frame is too short to be an EMCY (needs 8 bytes, a few drives send fewer: 3 are accepted).
bool decode_emcy(const can::Frame& f, Emcy& out) noexcept;
can::Frame encode_emcy(std::uint8_t node, const Emcy& e) noexcept;

// Text for an error code, most specific first ("over-current", "DC link over-voltage", ...),
// falling back to the code's class ("current", "voltage", ...).
const char* describe_emcy(std::uint16_t code) noexcept;

}  // namespace lindelta::canopen
