// The fault script of lindelta_simdrives --faults: every key is checked here.
#include "lindelta/config/fault_script_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "read_text.hpp"
#include "yaml_reader.hpp"

namespace lindelta {

namespace {

using config_detail::fail_at;
using config_detail::Map;
using config_detail::non_negative;

constexpr std::size_t kMaxBytes = 1u << 20;
constexpr std::size_t kMaxFaults = 10000;

sim::ScriptedFault read_fault(const Map& m, std::span<const int> nodes) {
  sim::ScriptedFault f;
  f.line = m.line("fault");
  const std::string name = m.string("fault");
  if (!sim::parse_fault_kind(name, f.kind))
    m.fail("fault", "unknown fault '" + name +
                        "'; known: emcy, warning, following_error, heartbeat_stop, silence, short_tpdo, "
                        "power_stage_loss, reboot, homing_no_switch, homing_no_bit12, homing_error");
  f.node = static_cast<int>(m.integer("node", 1, 127));
  if (!nodes.empty() && std::find(nodes.begin(), nodes.end(), f.node) == nodes.end()) {
    std::string known;
    for (const int n : nodes) known += (known.empty() ? "" : ", ") + std::to_string(n);
    m.fail("node", std::to_string(f.node) + " is none of the simulated drives (" + known + ")");
  }
  if (m.has("at") == m.has("cycle")) m.fail("fault", "needs exactly one of at: (seconds) or cycle: (SYNC count)");
  if (m.has("at")) f.at = m.number("at", non_negative(1e6));
  else f.cycle = m.integer("cycle", 0, 1'000'000'000'000LL);
  const bool coded = f.kind == sim::ScriptedFaultKind::Emcy || f.kind == sim::ScriptedFaultKind::Warning;
  if (coded) f.code = static_cast<std::uint16_t>(m.integer("code", 1, 0xFFFF));
  else if (m.has("code")) m.fail("code", "only for emcy and warning");
  f.persistent = m.boolean_or("persistent", false);
  if (f.persistent && f.kind != sim::ScriptedFaultKind::Emcy) m.fail("persistent", "only for emcy");
  if (m.has("for")) {
    f.duration = m.number("for", config_detail::positive(1e6));
    if (!sim::undoable(f.kind, f.persistent))
      m.fail("for", std::string("cannot be undone: ") + sim::to_string(f.kind) +
                        (f.kind == sim::ScriptedFaultKind::Emcy ? " (without persistent: true a reset clears it)" : ""));
  }
  return f;
}

}  // namespace

std::vector<sim::ScriptedFault> parse_fault_script(std::string_view text, const std::string& path,
                                                   std::span<const int> nodes) {
  if (text.find('\0') != std::string_view::npos) throw ConfigError(path, 0, "", "contains a NUL byte: not a YAML text file");
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    fail_at(path, e.mark, "YAML", "malformed: " + e.msg);
  }
  try {
    if (root.IsNull() || !root.IsDefined()) fail_at(path, root.Mark(), "", "empty: expected the key faults");
    const Map top(path, root, "", {"faults"});
    std::vector<sim::ScriptedFault> out;
    for (const Map& m : top.maps("faults", 1, kMaxFaults, {"fault", "node", "at", "cycle", "code", "persistent", "for"}))
      out.push_back(read_fault(m, nodes));
    return out;
  } catch (const YAML::Exception& e) {
    fail_at(path, e.mark, "YAML", e.msg);
  }
}

std::vector<sim::ScriptedFault> load_fault_script(const std::string& path, std::span<const int> nodes) {
  return parse_fault_script(config_detail::read_text(path, kMaxBytes), path, nodes);
}

}  // namespace lindelta
