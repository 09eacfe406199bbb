// Tables of CiA 301 / CiA 402 meanings: SDO aborts, EMCY codes, NMT and power states.
#include "lindelta/canopen/cia402.hpp"
#include "lindelta/canopen/emcy.hpp"
#include "lindelta/canopen/objects.hpp"
#include "lindelta/canopen/sdo_abort.hpp"
#include "lindelta/canopen/bring_up_error.hpp"
#include "lindelta/canopen/sdo_client.hpp"
#include "lindelta/canopen/sdo_error.hpp"

namespace lindelta::canopen {

const char* describe_abort(std::uint32_t code) noexcept {
  switch (code) {
    case 0x05030000: return "toggle bit not alternated";
    case 0x05040000: return "SDO protocol timed out";
    case 0x05040001: return "client/server command specifier not valid or unknown";
    case 0x05040002: return "invalid block size";
    case 0x05040003: return "invalid sequence number";
    case 0x05040004: return "CRC error";
    case 0x05040005: return "out of memory";
    case 0x06010000: return "unsupported access to an object";
    case 0x06010001: return "attempt to read a write only object";
    case 0x06010002: return "attempt to write a read only object";
    case 0x06020000: return "object does not exist in the object dictionary";
    case 0x06040041: return "object cannot be mapped to the PDO";
    case 0x06040042: return "the number and length of the objects to be mapped would exceed PDO length";
    case 0x06040043: return "general parameter incompatibility";
    case 0x06040047: return "general internal incompatibility in the device";
    case 0x06060000: return "access failed due to a hardware error";
    case 0x06070010: return "data type does not match, length of service parameter does not match";
    case 0x06070012: return "data type does not match, length of service parameter too high";
    case 0x06070013: return "data type does not match, length of service parameter too low";
    case 0x06090011: return "sub-index does not exist";
    case 0x06090030: return "invalid value for parameter";
    case 0x06090031: return "value of parameter written too high";
    case 0x06090032: return "value of parameter written too low";
    case 0x06090036: return "maximum value is less than minimum value";
    case 0x060A0023: return "resource not available: SDO connection";
    case 0x08000000: return "general error";
    case 0x08000020: return "data cannot be transferred or stored to the application";
    case 0x08000021: return "data cannot be transferred or stored to the application because of local control";
    case 0x08000022: return "data cannot be transferred or stored to the application because of the present device state";
    case 0x08000023: return "object dictionary dynamic generation fails or no object dictionary is present";
    case 0x08000024: return "no data available";
    default: return "unknown abort code";
  }
}

const char* describe_emcy(std::uint16_t code) noexcept {
  switch (code) {
    case 0x0000: return "error reset or no error";
    case 0x1000: return "generic error";
    case 0x2310: return "continuous over-current";
    case 0x2320: return "short circuit or earth leakage";
    case 0x2330: return "earth leakage";
    case 0x2340: return "short circuit";
    case 0x3110: return "mains over-voltage";
    case 0x3120: return "mains under-voltage";
    case 0x3210: return "DC link over-voltage";
    case 0x3220: return "DC link under-voltage";
    case 0x4210: return "excess temperature device";
    case 0x4310: return "excess temperature drive";
    case 0x5530: return "data storage (EEPROM/flash) error";
    case 0x6100: return "internal software error";
    case 0x6320: return "parameter error";
    case 0x7121: return "motor blocked";
    case 0x7305: return "incremental sensor 1 fault";
    case 0x7310: return "speed sensor error";
    case 0x7320: return "position sensor error";
    case 0x8110: return "CAN overrun (objects lost)";
    case 0x8120: return "CAN in error passive mode";
    case 0x8130: return "life guard or heartbeat error";
    case 0x8140: return "recovered from bus off";
    case 0x8150: return "CAN-ID collision";
    case 0x8210: return "PDO not processed due to length error";
    case 0x8220: return "PDO length exceeded";
    case 0x8240: return "unexpected SYNC data length";
    case 0x8250: return "RPDO timeout";
    case 0x8400: return "velocity speed controller error";
    case 0x8500: return "position controller error";
    case 0x8611: return "following error";
    case 0x8612: return "reference limit";
    case 0xFF00: return "device specific error";
    default: break;
  }
  switch (code >> 12) {
    case 0x1: return "generic error";
    case 0x2: return "current";
    case 0x3: return "voltage";
    case 0x4: return "temperature";
    case 0x5: return "device hardware";
    case 0x6: return "device software";
    case 0x7: return "additional modules (motor, sensor)";
    case 0x8: return (code >> 8) == 0x81 || (code >> 8) == 0x82 ? "communication" : "monitoring";
    case 0x9: return "external error";
    case 0xF: return "additional functions";
    default: return "unknown error code";
  }
}

const char* to_string(NmtState s) noexcept {
  switch (s) {
    case NmtState::BootUp: return "boot-up";
    case NmtState::Stopped: return "stopped";
    case NmtState::Operational: return "operational";
    case NmtState::PreOperational: return "pre-operational";
    case NmtState::Unknown: return "unknown (nothing heard)";
  }
  return "invalid";
}

const char* to_string(Cia402State s) noexcept {
  switch (s) {
    case Cia402State::NotReadyToSwitchOn: return "not ready to switch on";
    case Cia402State::SwitchOnDisabled: return "switch on disabled";
    case Cia402State::ReadyToSwitchOn: return "ready to switch on";
    case Cia402State::SwitchedOn: return "switched on";
    case Cia402State::OperationEnabled: return "operation enabled";
    case Cia402State::QuickStopActive: return "quick stop active";
    case Cia402State::FaultReactionActive: return "fault reaction active";
    case Cia402State::Fault: return "fault";
    case Cia402State::Unknown: return "unknown";
  }
  return "invalid";
}

const char* to_string(SdoState s) noexcept {
  switch (s) {
    case SdoState::Idle: return "idle";
    case SdoState::Busy: return "busy";
    case SdoState::Done: return "done";
    case SdoState::Aborted: return "aborted";
    case SdoState::TimedOut: return "timed out";
  }
  return "invalid";
}

const char* object_name(std::uint16_t i) noexcept {
  if (i >= od::rpdo_comm && i < od::rpdo_comm + 4) return "RPDO communication";
  if (i >= od::rpdo_map && i < od::rpdo_map + 4) return "RPDO mapping";
  if (i >= od::tpdo_comm && i < od::tpdo_comm + 4) return "TPDO communication";
  if (i >= od::tpdo_map && i < od::tpdo_map + 4) return "TPDO mapping";
  switch (i) {
    case od::device_type: return "device type";
    case od::error_register: return "error register";
    case od::cycle_period: return "communication cycle period";
    case od::device_name: return "device name";
    case od::consumer_heartbeat: return "consumer heartbeat time";
    case od::producer_heartbeat: return "producer heartbeat time";
    case od::identity: return "identity";
    case od::error_code: return "error code";
    case od::controlword: return "controlword";
    case od::statusword: return "statusword";
    case od::quick_stop_option: return "quick stop option code";
    case 0x6085: return "quick stop deceleration";
    case od::modes_of_operation: return "modes of operation";
    case od::modes_display: return "modes of operation display";
    case od::position_actual: return "position actual value";
    case od::following_error_window: return "following error window";
    case od::velocity_actual: return "velocity actual value";
    case od::target_torque: return "target torque";
    case od::max_torque: return "max torque";
    case od::rated_torque: return "motor rated torque";
    case od::torque_actual: return "torque actual value";
    case od::target_position: return "target position";
    case od::home_offset: return "home offset";
    case od::homing_method: return "homing method";
    case od::homing_speeds: return "homing speeds";
    case od::homing_acceleration: return "homing acceleration";
    case od::torque_offset: return "torque offset";
    case od::interpolation_period: return "interpolation time period";
    case od::supported_modes: return "supported drive modes";
    default: return "object";
  }
}

const char* to_string(SdoFailure f) noexcept {
  switch (f) {
    case SdoFailure::AbortedByDrive: return "aborted by the drive";
    case SdoFailure::BadAnswer: return "bad answer (aborted by the master)";
    case SdoFailure::Timeout: return "no answer in time";
    case SdoFailure::BadLength: return "value of the wrong size";
    case SdoFailure::SendFailed: return "could not send";
    case SdoFailure::ReceiveFailed: return "receive failed";
  }
  return "invalid";
}

const char* to_string(BringUpFailure f) noexcept {
  switch (f) {
    case BringUpFailure::NoBootUp: return "no boot-up";
    case BringUpFailure::DeviceTypeMismatch: return "device type mismatch";
    case BringUpFailure::IdentityMismatch: return "identity mismatch";
    case BringUpFailure::ModeUnsupported: return "mode not supported";
    case BringUpFailure::RatedTorqueMismatch: return "rated torque mismatch";
    case BringUpFailure::SdoFailed: return "SDO failure";
    case BringUpFailure::PdoMappingRefused: return "PDO mapping refused";
    case BringUpFailure::InterpolationPeriodRefused: return "interpolation period refused";
    case BringUpFailure::QuickStopRefused: return "quick stop settings refused";
    case BringUpFailure::ModeRefused: return "mode refused";
    case BringUpFailure::ModeNotConfirmed: return "mode not confirmed";
    case BringUpFailure::RebootedDuringConfiguration: return "rebooted during configuration";
    case BringUpFailure::DriveInFault: return "drive in fault";
    case BringUpFailure::FaultResetFailed: return "fault reset failed";
    case BringUpFailure::NotOperational: return "not operational";
    case BringUpFailure::BusFailure: return "bus failure";
    case BringUpFailure::Cancelled: return "cancelled";
  }
  return "invalid";
}

const char* to_string(EmcyClass c) noexcept {
  switch (c) {
    case EmcyClass::ErrorReset: return "error reset";
    case EmcyClass::Generic: return "generic";
    case EmcyClass::Current: return "current";
    case EmcyClass::Voltage: return "voltage";
    case EmcyClass::Temperature: return "temperature";
    case EmcyClass::DeviceHardware: return "device hardware";
    case EmcyClass::DeviceSoftware: return "device software";
    case EmcyClass::AdditionalModules: return "additional modules";
    case EmcyClass::Monitoring: return "monitoring";
    case EmcyClass::Communication: return "communication";
    case EmcyClass::Protocol: return "protocol";
    case EmcyClass::External: return "external";
    case EmcyClass::AdditionalFunctions: return "additional functions";
    case EmcyClass::DeviceSpecific: return "device specific";
    case EmcyClass::Unknown: return "unknown";
  }
  return "invalid";
}

}  // namespace lindelta::canopen
