// CiA 301 / CiA 402 vocabulary: the predefined connection set (COB-IDs per
// function and node), NMT commands and states, and the object-dictionary
// indices lindelta uses. Plain constants and constexpr helpers.
#pragma once
#include <cstdint>

namespace lindelta::canopen {

// Predefined connection set (CiA 301 §7.3.5): COB-ID = function base + node id.
namespace cob {
constexpr std::uint32_t nmt = 0x000;
constexpr std::uint32_t sync = 0x080;
constexpr std::uint32_t emcy = 0x080;      // + node
constexpr std::uint32_t tpdo1 = 0x180;     // + node, drive -> master
constexpr std::uint32_t rpdo1 = 0x200;     // + node, master -> drive
constexpr std::uint32_t tpdo2 = 0x280;
constexpr std::uint32_t rpdo2 = 0x300;
constexpr std::uint32_t tpdo3 = 0x380;
constexpr std::uint32_t rpdo3 = 0x400;
constexpr std::uint32_t tpdo4 = 0x480;
constexpr std::uint32_t rpdo4 = 0x500;
constexpr std::uint32_t sdo_tx = 0x580;    // + node, server (drive) -> client
constexpr std::uint32_t sdo_rx = 0x600;    // + node, client (master) -> server
constexpr std::uint32_t heartbeat = 0x700; // + node
constexpr std::uint32_t invalid = 0x80000000u;  // bit 31 of a PDO COB-ID: PDO not valid
}  // namespace cob

enum class Function : std::uint8_t { Nmt, Sync, Emcy, Tpdo1, Rpdo1, Tpdo2, Rpdo2, Tpdo3, Rpdo3, Tpdo4, Rpdo4,
                                     SdoTx, SdoRx, Heartbeat, Unknown };
struct CobInfo {
  Function function = Function::Unknown;
  std::uint8_t node = 0;  // 0 for NMT / SYNC
};
// Which function an 11-bit COB-ID carries in the predefined connection set.
constexpr CobInfo classify(std::uint32_t id) noexcept {
  if (id == cob::nmt) return {Function::Nmt, 0};
  if (id == cob::sync) return {Function::Sync, 0};
  if (id > 0x7FF) return {};
  const std::uint8_t node = static_cast<std::uint8_t>(id & 0x7F);
  if (node == 0) return {};
  switch (id & 0x780) {
    case 0x080: return {Function::Emcy, node};
    case 0x180: return {Function::Tpdo1, node};
    case 0x200: return {Function::Rpdo1, node};
    case 0x280: return {Function::Tpdo2, node};
    case 0x300: return {Function::Rpdo2, node};
    case 0x380: return {Function::Tpdo3, node};
    case 0x400: return {Function::Rpdo3, node};
    case 0x480: return {Function::Tpdo4, node};
    case 0x500: return {Function::Rpdo4, node};
    case 0x580: return {Function::SdoTx, node};
    case 0x600: return {Function::SdoRx, node};
    case 0x700: return {Function::Heartbeat, node};
    default: return {};
  }
}

// NMT commands (first byte of a COB-ID 0 frame; second byte: node, 0 = all).
enum class NmtCommand : std::uint8_t {
  Start = 0x01,
  Stop = 0x02,
  EnterPreOperational = 0x80,
  ResetNode = 0x81,
  ResetCommunication = 0x82,
};

// NMT states as a heartbeat carries them.
enum class NmtState : std::uint8_t {
  BootUp = 0x00,
  Stopped = 0x04,
  Operational = 0x05,
  PreOperational = 0x7F,
  Unknown = 0xFF,  // nothing heard yet
};
const char* to_string(NmtState s) noexcept;

// Object dictionary indices.
namespace od {
constexpr std::uint16_t device_type = 0x1000;
constexpr std::uint16_t error_register = 0x1001;
constexpr std::uint16_t error_history = 0x1003;     // pre-defined error field: sub 0 count, 1.. newest first
constexpr std::uint16_t sync_cob_id = 0x1005;
constexpr std::uint16_t cycle_period = 0x1006;     // SYNC period [µs]
constexpr std::uint16_t device_name = 0x1008;
constexpr std::uint16_t consumer_heartbeat = 0x1016;
constexpr std::uint16_t producer_heartbeat = 0x1017;  // [ms]
constexpr std::uint16_t emcy_cob_id = 0x1014;    // bit 31: no EMCY
constexpr std::uint16_t identity = 0x1018;
constexpr std::uint16_t error_behaviour = 0x1029;  // sub 1, communication error: 0 pre-operational, 1 no change, 2 stopped
constexpr std::uint16_t rpdo_comm = 0x1400;  // + n (0..3)
constexpr std::uint16_t rpdo_map = 0x1600;
constexpr std::uint16_t tpdo_comm = 0x1800;
constexpr std::uint16_t tpdo_map = 0x1A00;
constexpr std::uint16_t abort_connection = 0x6007;  // on a communication error: 0 none, 1 fault, 2 disable voltage, 3 quick stop
constexpr std::uint16_t error_code = 0x603F;
constexpr std::uint16_t controlword = 0x6040;
constexpr std::uint16_t statusword = 0x6041;
constexpr std::uint16_t quick_stop_option = 0x605A;   // 0 coast; 1-4 stop, then switch on disabled; 5-8 stop and stay
constexpr std::uint16_t halt_option = 0x605D;
constexpr std::uint16_t fault_reaction_option = 0x605E;  // 0 coast; 1 slow-down ramp; 2 quick-stop ramp; 3, 4 at the limit
constexpr std::uint16_t modes_of_operation = 0x6060;
constexpr std::uint16_t modes_display = 0x6061;
constexpr std::uint16_t position_actual = 0x6064;
constexpr std::uint16_t following_error_window = 0x6065;
constexpr std::uint16_t following_error_timeout = 0x6066;  // [ms]
constexpr std::uint16_t velocity_actual = 0x606C;
constexpr std::uint16_t target_torque = 0x6071;
constexpr std::uint16_t max_torque = 0x6072;
constexpr std::uint16_t rated_torque = 0x6076;  // [mN·m]
constexpr std::uint16_t torque_actual = 0x6077;
constexpr std::uint16_t target_position = 0x607A;
constexpr std::uint16_t home_offset = 0x607C;            // [position units] position actual at the home position
constexpr std::uint16_t homing_method = 0x6098;          // INTEGER8
constexpr std::uint16_t homing_speeds = 0x6099;          // sub 1 search for switch, sub 2 search for zero [units/s]
constexpr std::uint16_t homing_acceleration = 0x609A;    // [units/s²]
constexpr std::uint16_t profile_deceleration = 0x6084;     // the slow-down ramp [position units/s²]
constexpr std::uint16_t quick_stop_deceleration = 0x6085;  // the quick-stop ramp [position units/s²]
constexpr std::uint16_t torque_offset = 0x60B2;
constexpr std::uint16_t interpolation_period = 0x60C2;  // sub 1: value, sub 2: 10^index s
constexpr std::uint16_t supported_modes = 0x6502;
}  // namespace od

constexpr std::uint32_t device_profile_402 = 402;  // low 16 bits of 0x1000

// CiA 402 modes of operation (0x6060) and their bit in 0x6502.
constexpr std::int8_t mode_homing = 6;
constexpr std::int8_t mode_csp = 8;
constexpr std::int8_t mode_cst = 10;
constexpr std::uint32_t supported_mode_bit(std::int8_t mode) noexcept {
  return mode >= 1 && mode <= 10 ? 1u << (mode - 1) : 0u;
}

// The CiA 301 / 402 name of an object lindelta uses ("motor rated torque"), "object" otherwise.
const char* object_name(std::uint16_t index) noexcept;

}  // namespace lindelta::canopen
