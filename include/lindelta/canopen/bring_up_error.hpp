// Why bringing the drives up failed: one code per cause, with the node and the
// object it concerns, so a caller (or a test) acts on fields, not on text.
// lely-core's boot-error letters (CiA 302-2) are the model; where one of them
// is the same condition its letter is given.
#pragma once
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "lindelta/canopen/sdo_error.hpp"
#include "lindelta/error.hpp"

namespace lindelta::canopen {

enum class BringUpFailure : std::uint8_t {
  NoBootUp,                     // no boot-up message after NMT reset node within bus.boot_timeout
  DeviceTypeMismatch,           // 'C': 0x1000 is not a CiA 402 device; value() = 0x1000
  IdentityMismatch,             // 'D' 'M' 'N' 'O': 0x1018:01..04 is not the configured one; value() = the drive's
  ModeUnsupported,              // 0x6502 does not list the configured mode; value() = 0x6502
  RatedTorqueMismatch,          // 0x6076 is 0 or differs from the configuration; value() = 0x6076 [mN·m]
  SdoFailed,                    // 'J': a configuration SDO failed; sdo() has the transfer
  PdoMappingRefused,            // the drive refused lindelta's mapping, or fixes another; value() = abort code or 0
  InterpolationPeriodRefused,   // 0x60C2 cannot express the cycle period (in the drive's fixed unit)
  QuickStopRefused,             // 0x605A / 0x6085 refused or read back different; value() = what was read
  ModeRefused,                  // the drive aborted the 0x6060 write; value() = abort code
  ModeNotConfirmed,             // 0x6061 did not show the mode within mode_timeout; value() = last 0x6061
  RebootedDuringConfiguration,  // the node kept sending boot-ups while being configured
  DriveInFault,                 // in Fault at bring-up without reset_faults; value() = 0x603F
  FaultResetFailed,             // reset_faults: still in Fault after the reset edge; value() = 0x603F
  NotOperational,               // 'K'-like: no heartbeat in state operational after NMT start; value() = NMT state
  BusFailure,                   // the bus refused frames (send/receive error, buffer full for the SDO timeout)
  Cancelled,                    // the cancel flag (Master::set_cancel) was raised during a blocking wait
};
const char* to_string(BringUpFailure f) noexcept;

class BringUpError : public Error {
 public:
  // node 0: the bus or every node; index 0: no object concerned.
  BringUpError(BringUpFailure failure, int node, std::uint16_t index, std::uint8_t subindex, std::uint32_t value,
               const std::string& text)
      : Error(ErrorKind::Bus, text), failure_(failure), node_(node), index_(index), sub_(subindex), value_(value) {}
  BringUpError(const SdoError& sdo)  // SdoFailed, with the transfer's fields
      : Error(ErrorKind::Bus, sdo.what()), failure_(BringUpFailure::SdoFailed), node_(sdo.node()), index_(sdo.index()),
        sub_(sdo.subindex()), value_(sdo.abort_code()), sdo_(sdo) {}

  BringUpFailure failure() const noexcept { return failure_; }
  int node() const noexcept { return node_; }
  std::uint16_t index() const noexcept { return index_; }
  std::uint8_t subindex() const noexcept { return sub_; }
  std::uint32_t value() const noexcept { return value_; }
  const SdoError* sdo() const noexcept { return sdo_ ? &*sdo_ : nullptr; }

 private:
  BringUpFailure failure_;
  int node_;
  std::uint16_t index_;
  std::uint8_t sub_;
  std::uint32_t value_;
  std::optional<SdoError> sdo_;
};

}  // namespace lindelta::canopen
