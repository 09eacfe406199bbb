#include "lindelta/canopen/cia402.hpp"

namespace lindelta::canopen {

namespace {

// CiA 402 statusword coding: mask -> value per state (one table for both ends).
struct Pattern {
  Cia402State state;
  std::uint16_t mask, value;
};
constexpr Pattern kStates[] = {
    {Cia402State::NotReadyToSwitchOn, 0x4F, 0x00}, {Cia402State::SwitchOnDisabled, 0x4F, 0x40},
    {Cia402State::ReadyToSwitchOn, 0x6F, 0x21},    {Cia402State::SwitchedOn, 0x6F, 0x23},
    {Cia402State::OperationEnabled, 0x6F, 0x27},   {Cia402State::QuickStopActive, 0x6F, 0x07},
    {Cia402State::FaultReactionActive, 0x4F, 0x0F}, {Cia402State::Fault, 0x4F, 0x08},
};

}  // namespace

Cia402State decode_state(std::uint16_t s) noexcept {
  for (const Pattern& p : kStates)
    if ((s & p.mask) == p.value) return p.state;
  return Cia402State::Unknown;
}

std::uint16_t statusword_of(Cia402State s) noexcept {
  for (const Pattern& p : kStates)
    if (p.state == s) return static_cast<std::uint16_t>(p.value | (p.mask & sw::quick_stop ? 0 : sw::quick_stop));
  return 0;
}

Cia402Command decode_controlword(std::uint16_t c, std::uint16_t previous) noexcept {
  if ((c & cw::fault_reset) && !(previous & cw::fault_reset)) return Cia402Command::FaultReset;
  if ((c & 0x02) == 0) return Cia402Command::DisableVoltage;
  if ((c & 0x06) == 0x02) return Cia402Command::QuickStop;
  if (c & cw::fault_reset) return Cia402Command::None;
  if ((c & 0x07) == 0x06) return Cia402Command::Shutdown;
  if ((c & 0x0F) == 0x07) return Cia402Command::SwitchOn;
  return Cia402Command::EnableOperation;  // 1111: the only code left
}

Cia402Transition device_transition(Cia402State from, Cia402Command c, bool quick_stop_may_reenable) noexcept {
  using S = Cia402State;
  using C = Cia402Command;
  switch (from) {
    case S::SwitchOnDisabled:
      if (c == C::Shutdown) return {S::ReadyToSwitchOn, 2};
      break;
    case S::ReadyToSwitchOn:
      if (c == C::SwitchOn) return {S::SwitchedOn, 3};
      if (c == C::EnableOperation) return {S::OperationEnabled, 3, 4};
      if (c == C::DisableVoltage || c == C::QuickStop) return {S::SwitchOnDisabled, 7};
      break;
    case S::SwitchedOn:
      if (c == C::EnableOperation) return {S::OperationEnabled, 4};
      if (c == C::Shutdown) return {S::ReadyToSwitchOn, 6};
      if (c == C::DisableVoltage || c == C::QuickStop) return {S::SwitchOnDisabled, 10};
      break;
    case S::OperationEnabled:
      if (c == C::SwitchOn) return {S::SwitchedOn, 5};
      if (c == C::Shutdown) return {S::ReadyToSwitchOn, 8};
      if (c == C::DisableVoltage) return {S::SwitchOnDisabled, 9};
      if (c == C::QuickStop) return {S::QuickStopActive, 11};
      break;
    case S::QuickStopActive:
      if (c == C::DisableVoltage) return {S::SwitchOnDisabled, 12};
      if (c == C::EnableOperation && quick_stop_may_reenable) return {S::OperationEnabled, 16};
      break;
    case S::Fault:
      if (c == C::FaultReset) return {S::SwitchOnDisabled, 15};
      break;
    default:  // not ready to switch on, fault reaction active: no command applies
      break;
  }
  return {from, 0};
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
