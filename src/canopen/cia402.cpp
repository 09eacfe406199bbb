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
  switch (state) {
    case S::SwitchOnDisabled:
      return goal == Cia402Goal::Shutdown || goal == Cia402Goal::Enabled ? cw::shutdown : cw::disable_voltage;
    case S::ReadyToSwitchOn:
    case S::SwitchedOn:
      switch (goal) {
        case Cia402Goal::Shutdown: return cw::shutdown;  // transition 6 (or stay)
        case Cia402Goal::Enabled: return state == S::ReadyToSwitchOn ? cw::switch_on : cw::enable_operation;
        case Cia402Goal::QuickStop: return cw::quick_stop;  // 7 / 10: to Switch on disabled
        case Cia402Goal::DisableVoltage: return cw::disable_voltage;
      }
      break;
    case S::OperationEnabled:
      switch (goal) {
        case Cia402Goal::Shutdown: return cw::shutdown;  // 8
        case Cia402Goal::Enabled: return cw::enable_operation;
        case Cia402Goal::QuickStop: return cw::quick_stop;  // 11
        case Cia402Goal::DisableVoltage: return cw::disable_voltage;  // 9
      }
      break;
    case S::QuickStopActive:
      // Held by Quick stop; every other goal leaves through Switch on disabled (12).
      return goal == Cia402Goal::QuickStop ? cw::quick_stop : cw::disable_voltage;
    default:  // Not ready to switch on, Fault reaction active, Fault, unknown
      break;
  }
  return cw::disable_voltage;
}

const char* to_string(Cia402Goal g) noexcept {
  switch (g) {
    case Cia402Goal::Shutdown: return "shutdown (ready to switch on)";
    case Cia402Goal::Enabled: return "operation enabled";
    case Cia402Goal::QuickStop: return "quick stop";
    case Cia402Goal::DisableVoltage: return "disable voltage (switch on disabled)";
  }
  return "invalid";
}

}  // namespace lindelta::canopen
