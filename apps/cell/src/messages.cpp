#include "lindelta/cell/group_state.hpp"
#include "lindelta/cell/messages.hpp"

namespace lindelta::cell {

const char* to_string(GroupState s) noexcept {
  switch (s) {
    case GroupState::Disabled: return "disabled";
    case GroupState::Standby: return "standby";
    case GroupState::Homing: return "homing";
    case GroupState::Moving: return "moving";
    case GroupState::Stopping: return "stopping";
    case GroupState::ErrorStop: return "error_stop";
  }
  return "?";
}

const char* to_string(JobKind k) noexcept { return k == JobKind::Move ? "move" : "pick_place"; }

const char* to_string(Outcome o) noexcept {
  switch (o) {
    case Outcome::Reached: return "reached";
    case Outcome::Stopped: return "stopped";
    case Outcome::Cancelled: return "cancelled";
    case Outcome::Faulted: return "faulted";
  }
  return "?";
}

}  // namespace lindelta::cell
