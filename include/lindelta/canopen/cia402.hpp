// The CiA 402 power state machine seen from the master: decode the state from
// the statusword (mask -> value table of docs/canopen.md), and compute, every
// cycle and without waiting, the controlword that walks the drive one step
// toward the wanted state (ICube's shape: decode, decide, never block).
#pragma once
#include <cstdint>

namespace lindelta::canopen {

enum class Cia402State : std::uint8_t {
  NotReadyToSwitchOn,
  SwitchOnDisabled,
  ReadyToSwitchOn,
  SwitchedOn,
  OperationEnabled,
  QuickStopActive,
  FaultReactionActive,
  Fault,
  Unknown,  // no statusword yet, or a bit pattern CiA 402 does not define
};
const char* to_string(Cia402State s) noexcept;

Cia402State decode_state(std::uint16_t statusword) noexcept;

// Fault or Fault reaction active: the drive is handling a fault; no goal enables it.
constexpr bool in_fault(Cia402State s) noexcept {
  return s == Cia402State::Fault || s == Cia402State::FaultReactionActive;
}

namespace sw {  // statusword bits
constexpr std::uint16_t voltage_enabled = 1u << 4;
constexpr std::uint16_t quick_stop = 1u << 5;  // 0 = quick stop active
constexpr std::uint16_t warning = 1u << 7;
constexpr std::uint16_t remote = 1u << 9;
constexpr std::uint16_t target_reached = 1u << 10;
constexpr std::uint16_t internal_limit = 1u << 11;
constexpr std::uint16_t following = 1u << 12;        // CSP/CST: drive follows the command value
constexpr std::uint16_t following_error = 1u << 13;  // CSP
// Homing mode (6): bits 13, 12, 10 = 0 0 0 in progress, 0 0 1 interrupted or not
// started, 0 1 0 attained (target not yet reached), 0 1 1 completed, 1 0 x error.
constexpr std::uint16_t homing_attained = 1u << 12;
constexpr std::uint16_t homing_error = 1u << 13;
}  // namespace sw

namespace cw {  // controlword commands
constexpr std::uint16_t disable_voltage = 0x0000;
constexpr std::uint16_t quick_stop = 0x0002;
constexpr std::uint16_t shutdown = 0x0006;
constexpr std::uint16_t switch_on = 0x0007;
constexpr std::uint16_t disable_operation = 0x0007;
constexpr std::uint16_t enable_operation = 0x000F;
constexpr std::uint16_t fault_reset = 0x0080;
constexpr std::uint16_t halt = 0x0100;
constexpr std::uint16_t homing_start = 0x0010;  // bit 4 in homing mode: its rising edge starts the homing
}  // namespace cw

// What the master wants the drive to be in. In Fault, Fault reaction active,
// Not ready to switch on or an unknown state every goal sends 0x0000 (Disable
// voltage): no goal can take a drive out of Fault or enable it from there; a
// fault reset is a separate, explicit request (DriveProxy::request_fault_reset).
enum class Cia402Goal : std::uint8_t {
  Shutdown,        // Ready to switch on (0x06): power stage off, one step from enabling;
                   //   from Quick stop active through Switch on disabled
  Enabled,         // Operation enabled (0x06, 0x07, 0x0F one step per cycle); from Quick stop
                   //   active through Switch on disabled, never by transition 16
  QuickStop,       // Quick stop active from Operation enabled (0x02) and held there; then the
                   //   drive's 0x605A decides; a drive not enabled goes to Switch on disabled
  DisableVoltage,  // Switch on disabled (0x00) from every state
};
const char* to_string(Cia402Goal g) noexcept;

// The controlword that moves a drive in `state` one step toward `goal`
// (bit 7 always clear).
std::uint16_t next_controlword(Cia402State state, Cia402Goal goal) noexcept;

// ---- The device's end of the same encoding (a drive, e.g. lindelta::sim's).

// The statusword bits 0-3, 5 and 6 that show state `s` (for every defined
// state, decode_state(statusword_of(s)) == s). Bit 5 is set where the state
// leaves it free, i.e. except in Quick stop active; the device adds bit 4
// (voltage enabled), bit 7 and bits 8-15.
std::uint16_t statusword_of(Cia402State s) noexcept;

// A device command, decoded from a controlword (CiA 402 command coding).
// Switch on and Disable operation share a code (0x07), as do Enable operation
// and Switch on + enable operation (0x0F): the state tells them apart.
enum class Cia402Command : std::uint8_t {
  None,            // bit 7 held high without an edge, or no command coded
  Shutdown,        // x110
  SwitchOn,        // 0111
  EnableOperation, // 1111
  DisableVoltage,  // xx0x (bit 7 ignored: always honoured)
  QuickStop,       // x01x (bit 7 ignored: always honoured)
  FaultReset,      // bit 7 rising edge
};
Cia402Command decode_controlword(std::uint16_t controlword, std::uint16_t previous) noexcept;

// Where a command takes a device in state `from`, with the CiA 402
// transition numbers (first = 0: no transition; Enable operation from Ready
// to switch on takes 3 then 4). Quick stop active returns to Operation enabled
// (16) only if the quick stop option code allows it (5..8); Fault reset (15)
// leaves Fault only once the device's fault condition is gone: the caller's.
struct Cia402Transition {
  Cia402State to = Cia402State::Unknown;
  std::uint8_t first = 0, second = 0;
};
Cia402Transition device_transition(Cia402State from, Cia402Command c, bool quick_stop_may_reenable) noexcept;

}  // namespace lindelta::canopen
