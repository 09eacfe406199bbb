// What a homing did, for the report: each step with its cycle and bus time,
// and per axis the method and the reference before and after. Kept by the
// Controller (Controller::homing_record()), fixed size: nothing allocates.
#pragma once
#include <array>
#include <cstdint>

#include "lindelta/can/bus.hpp"
#include "lindelta/canopen/homing_config.hpp"
#include "lindelta/model/types.hpp"

namespace lindelta::controller {

enum class HomingEventKind : std::uint8_t {
  Requested,   // home() accepted
  Configured,  // node: mode 6 confirmed, method / speeds / acceleration / offset read back
  Enabled,     // every drive taking part in Operation enabled
  Started,     // node: bit 4's rising edge sent
  Attained,    // node: bits 10 and 12 (the drive's reference)
  Failed,      // node: its homing failed (the report's cause says why)
  Standstill,  // every drive at rest
  PoweredOff,  // every drive in the final state
  Restored,    // node: the run's mode confirmed (0x6061)
  Checked,     // the measured platform position (FK of the three readings) is in the workspace
  Refused,     // ... it is not: the reference is wrong, nothing moves
};
const char* to_string(HomingEventKind k) noexcept;

struct HomingEvent {
  HomingEventKind kind = HomingEventKind::Requested;
  int node = 0;  // 0: every drive
  std::uint64_t cycle = 0;
  can::Nanos at{0};
};

struct AxisReference {
  int node = 0;
  canopen::EncoderKind encoder = canopen::EncoderKind::Absolute;
  bool homed = false;           // taking part in this homing
  std::int8_t method = 0;
  bool before = false, after = false;  // referenced before the homing and once it ended
  double d_before = 0, d_after = 0;    // [m] the slider position the drive's counts mean, before and after
  std::int32_t counts_before = 0, counts_after = 0;
};

struct HomingRecord {
  static constexpr int capacity = 32;
  bool requested = false;  // a homing was requested since construction (or the last reset of this record)
  bool completed = false;  // ... and came back to Configured with its positions checked
  std::array<HomingEvent, capacity> events{};
  int count = 0;           // events kept (the first `capacity`)
  std::array<AxisReference, 3> axes{};
  Vec3 platform = Vec3::Zero();  // FK of the positions after homing (Checked)

  void add(HomingEventKind k, int node, std::uint64_t cycle, can::Nanos at) noexcept {
    if (count < capacity) events[static_cast<std::size_t>(count++)] = {k, node, cycle, at};
  }
};

}  // namespace lindelta::controller
