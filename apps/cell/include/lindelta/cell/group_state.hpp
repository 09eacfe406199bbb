// The PLCopen group state (Motion Control Part 4, the axes group) the cell
// shows on top of the controller's lifecycle (docs/serve.md: Group states).
#pragma once
#include <cstdint>

namespace lindelta::cell {

enum class GroupState : std::uint8_t { Disabled, Standby, Homing, Moving, Stopping, ErrorStop };
const char* to_string(GroupState s) noexcept;  // "disabled", "standby", ... "error_stop"

}  // namespace lindelta::cell
