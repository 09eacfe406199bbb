#include "lindelta/canopen/cia402.hpp"

namespace lindelta::canopen {

Cia402State decode_state(std::uint16_t s) noexcept {
  if ((s & 0x4F) == 0x00) return Cia402State::NotReadyToSwitchOn;
  if ((s & 0x4F) == 0x40) return Cia402State::SwitchOnDisabled;
  if ((s & 0x6F) == 0x21) return Cia402State::ReadyToSwitchOn;
  if ((s & 0x6F) == 0x23) return Cia402State::SwitchedOn;
  if ((s & 0x6F) == 0x27) return Cia402State::OperationEnabled;
  if ((s & 0x6F) == 0x07) return Cia402State::QuickStopActive;
  if ((s & 0x4F) == 0x0F) return Cia402State::FaultReactionActive;
  if ((s & 0x4F) == 0x08) return Cia402State::Fault;
  return Cia402State::Unknown;
}

std::uint16_t next_controlword(Cia402State state, Cia402Goal goal) noexcept {
  using S = Cia402State;
  switch (goal) {
    case Cia402Goal::Enabled:
      switch (state) {
        case S::SwitchOnDisabled: return cw::shutdown;
        case S::ReadyToSwitchOn: return cw::switch_on;
        case S::SwitchedOn: return cw::enable_operation;
        case S::OperationEnabled: return cw::enable_operation;
        // Leave quick stop through switch-on disabled, then walk up again.
        case S::QuickStopActive: return cw::disable_voltage;
        default: return cw::disable_voltage;
      }
    case Cia402Goal::Disabled:
      switch (state) {
        case S::SwitchOnDisabled: return cw::shutdown;
        case S::ReadyToSwitchOn: return cw::shutdown;
        case S::SwitchedOn: return cw::shutdown;
        case S::OperationEnabled: return cw::shutdown;
        case S::QuickStopActive: return cw::disable_voltage;
        default: return cw::disable_voltage;
      }
    case Cia402Goal::QuickStop:
      switch (state) {
        case S::OperationEnabled: return cw::quick_stop;
        case S::QuickStopActive: return cw::quick_stop;
        case S::SwitchedOn:
        case S::ReadyToSwitchOn: return cw::quick_stop;  // both go to switch-on disabled
        default: return cw::disable_voltage;
      }
  }
  return cw::disable_voltage;
}

}  // namespace lindelta::canopen
