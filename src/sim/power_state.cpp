#include "power_state.hpp"

namespace lindelta::sim::detail {

using canopen::Cia402State;

canopen::Cia402Transition PowerState::command(std::uint16_t c, bool quick_stop_may_reenable,
                                              bool fault_present) noexcept {
  const canopen::Cia402Command cmd = canopen::decode_controlword(c, last_cw_);
  last_cw_ = c;
  canopen::Cia402Transition t = canopen::device_transition(state_, cmd, quick_stop_may_reenable);
  if (t.first == 15 && fault_present) t = {state_, 0, 0};
  state_ = t.to;
  return t;
}

canopen::Cia402Transition PowerState::internal(canopen::Cia402Command c) noexcept {
  const canopen::Cia402Transition t = canopen::device_transition(state_, c, false);
  state_ = t.to;
  return t;
}

void PowerState::power_on() noexcept {
  state_ = Cia402State::NotReadyToSwitchOn;
  last_cw_ = 0;
}

void PowerState::initialised() noexcept {
  if (state_ == Cia402State::NotReadyToSwitchOn) state_ = Cia402State::SwitchOnDisabled;
}

void PowerState::fault() noexcept {
  if (state_ != Cia402State::Fault) state_ = Cia402State::FaultReactionActive;
}

void PowerState::reaction_done() noexcept {
  if (state_ == Cia402State::FaultReactionActive) state_ = Cia402State::Fault;
}

void PowerState::quick_stop_done() noexcept {
  if (state_ == Cia402State::QuickStopActive) state_ = Cia402State::SwitchOnDisabled;
}

std::uint16_t PowerState::statusword(bool voltage, bool warning) const noexcept {
  return static_cast<std::uint16_t>(canopen::statusword_of(state_) | (voltage ? canopen::sw::voltage_enabled : 0) |
                                    (warning ? canopen::sw::warning : 0) | canopen::sw::remote);
}

}  // namespace lindelta::sim::detail
