// The drive's end of the CiA 402 power state machine: the state, the
// controlword last seen (for the fault-reset edge), and the statusword it
// shows. Commands and their transitions are canopen's encoding
// (decode_controlword, device_transition, statusword_of), shared with the
// master; what a transition does to the motor is the drive's.
#pragma once
#include <cstdint>

#include "lindelta/canopen/cia402.hpp"

namespace lindelta::sim::detail {

class PowerState {
 public:
  canopen::Cia402State state() const noexcept { return state_; }
  std::uint16_t last_controlword() const noexcept { return last_cw_; }

  // A controlword by RPDO or SDO. `fault_present`: a fault reset cannot leave Fault.
  canopen::Cia402Transition command(std::uint16_t controlword, bool quick_stop_may_reenable,
                                    bool fault_present) noexcept;
  // A command the device gives itself (0x6007 abort connection): as a
  // controlword would, without touching the fault-reset edge.
  canopen::Cia402Transition internal(canopen::Cia402Command c) noexcept;
  void power_on() noexcept;        // Not ready to switch on (transition 0)
  void initialised() noexcept;     // -> Switch on disabled (transition 1)
  void fault() noexcept;           // a fault occurs: -> Fault reaction active (13)
  void reaction_done() noexcept;   // Fault reaction active -> Fault (14)
  void quick_stop_done() noexcept; // Quick stop active -> Switch on disabled (12, by the option code)

  // The state's bits, bit 4 while the power stage has voltage, bit 7 for a
  // warning, remote (bit 9).
  std::uint16_t statusword(bool voltage, bool warning) const noexcept;

 private:
  canopen::Cia402State state_ = canopen::Cia402State::NotReadyToSwitchOn;
  std::uint16_t last_cw_ = 0;
};

}  // namespace lindelta::sim::detail
