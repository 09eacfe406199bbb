// A fault script (lindelta_simdrives --faults FILE.yaml), read with the
// config's strictness: "file:line: key: what" for an unknown key, a missing
// or doubled time, an unknown fault, a value out of range. The format
// (docs/simulated-drives.md):
//
//   faults:
//     - {at: 2.0, node: 2, fault: emcy, code: 0x2310}       # [s] after power-on
//     - {cycle: 1500, node: 1, fault: following_error, for: 0.5}  # the drive's 1500th SYNC
//     - {at: 3.0, node: 3, fault: heartbeat_stop}
//     - {at: 4.0, node: 1, fault: emcy, code: 0x4310, persistent: true, for: 1.0}
//
// fault: emcy | warning | following_error | heartbeat_stop | silence |
// short_tpdo | power_stage_loss | reboot (sim/fault_script.hpp says what each does).
#pragma once
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "lindelta/config/error.hpp"
#include "lindelta/sim/fault_script.hpp"

namespace lindelta {

// Throws ConfigError; with `nodes`, also for a node none of them.
std::vector<sim::ScriptedFault> load_fault_script(const std::string& path, std::span<const int> nodes = {});
std::vector<sim::ScriptedFault> parse_fault_script(std::string_view yaml_text, const std::string& path,
                                                   std::span<const int> nodes = {});

}  // namespace lindelta
