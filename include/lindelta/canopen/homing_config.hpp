// Where the sliders are: what kind of encoder each axis has, and how a drive
// finds its reference (CiA 402 homing, mode 6), in the slider's SI units; the
// master converts to the drive's units (0x6099, 0x609A, 0x607C) with the
// axis's AxisScaling. docs/homing.md explains every field.
#pragma once
#include <cstdint>

namespace lindelta::canopen {

enum class EncoderKind : std::uint8_t {
  Absolute,     // count 0 is a fixed slider position (AxisConfig::home_offset): no homing needed
  Incremental,  // counts from wherever the slider stood at power-up: no motion before homing
};
const char* to_string(EncoderKind k) noexcept;

// The homing methods lindelta knows (0x6098); any other value is refused.
//   17 / 18  negative / positive limit switch
//   19 / 20  positive home switch (active above its edge), final approach negative / positive
//   21 / 22  negative home switch (active below its edge), final approach positive / negative
//   33 / 34  index pulse in the negative / positive direction
//   35 / 37  the current position (no motion: the reference is wherever the slider stands)
//   -1 / -2  negative / positive hard stop, then the index pulse (manufacturer specific, common)
bool known_homing_method(int method) noexcept;
const char* describe_homing_method(int method) noexcept;

// How the drives home, the same for every axis (method and offset are per axis, AxisConfig).
struct HomingConfig {
  double search_speed = 0.05;  // [m/s] 0x6099:01, the search for the switch (or hard stop)
  double zero_speed = 0.005;   // [m/s] 0x6099:02, the final approach to the edge or index
  double acceleration = 0.5;   // [m/s²] 0x609A
  double timeout = 30;         // [s] from the start (bit 4 rising edge) to homing attained, per drive
  // [m/s] a change of the position between two TPDOs faster than this is no
  // motion but a lost count: the reference is lost (0: never checked).
  double jump_speed = 0;
};

// What bring-up sends to restart each drive's communication (CiA 301 NMT).
enum class NmtReset : std::uint8_t {
  Communication,  // reset communication (0x82): the application and its homing reference survive
  Node,           // reset node (0x81): many drives restart their application and lose the reference
};

}  // namespace lindelta::canopen
