#include "lindelta/sim/fault_script.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace lindelta::sim {

namespace {
struct Name {
  ScriptedFaultKind kind;
  const char* name;
};
constexpr Name kNames[] = {
    {ScriptedFaultKind::Emcy, "emcy"},
    {ScriptedFaultKind::Warning, "warning"},
    {ScriptedFaultKind::FollowingError, "following_error"},
    {ScriptedFaultKind::HeartbeatStop, "heartbeat_stop"},
    {ScriptedFaultKind::Silence, "silence"},
    {ScriptedFaultKind::ShortTpdo, "short_tpdo"},
    {ScriptedFaultKind::PowerStageLoss, "power_stage_loss"},
    {ScriptedFaultKind::Reboot, "reboot"},
    {ScriptedFaultKind::HomingNoSwitch, "homing_no_switch"},
    {ScriptedFaultKind::HomingNoBit12, "homing_no_bit12"},
    {ScriptedFaultKind::HomingError, "homing_error"},
};
}  // namespace

const char* to_string(ScriptedFaultKind k) noexcept {
  for (const Name& n : kNames)
    if (n.kind == k) return n.name;
  return "unknown";
}

bool parse_fault_kind(std::string_view name, ScriptedFaultKind& out) noexcept {
  for (const Name& n : kNames)
    if (name == n.name) {
      out = n.kind;
      return true;
    }
  return false;
}

bool undoable(ScriptedFaultKind k, bool persistent) noexcept {
  switch (k) {
    case ScriptedFaultKind::Emcy: return persistent;
    case ScriptedFaultKind::Warning:
    case ScriptedFaultKind::Reboot: return false;
    default: return true;
  }
}

FaultSchedule::FaultSchedule(std::vector<ScriptedFault> faults, std::span<SimDrive* const> drives,
                             const std::string& file) {
  for (ScriptedFault& f : faults) {
    Item it;
    std::string nodes;
    for (SimDrive* d : drives) {
      if (d->node() == f.node) it.drive = d;
      nodes += (nodes.empty() ? "" : ", ") + std::to_string(d->node());
    }
    if (!it.drive)
      throw std::invalid_argument(
          fmt::format("{}:{}: node: {} is none of the simulated drives ({})", file, f.line, f.node, nodes));
    it.f = f;
    items_.push_back(it);
  }
}

void FaultSchedule::apply(Item& it, can::Nanos now) noexcept {
  SimDrive& d = *it.drive;
  switch (it.f.kind) {
    case ScriptedFaultKind::Emcy: d.inject_fault(it.f.code, it.f.persistent); break;
    case ScriptedFaultKind::Warning: d.raise_warning(it.f.code); break;
    case ScriptedFaultKind::FollowingError: d.set_position_error(true); break;
    case ScriptedFaultKind::HeartbeatStop: d.set_heartbeat(false); break;
    case ScriptedFaultKind::Silence: d.set_silent(true); break;
    case ScriptedFaultKind::ShortTpdo: d.set_short_tpdo(true); break;
    case ScriptedFaultKind::PowerStageLoss: d.set_power_stage(false); break;
    case ScriptedFaultKind::Reboot: d.reboot(now); break;
    case ScriptedFaultKind::HomingNoSwitch: d.set_homing_no_switch(true); break;
    case ScriptedFaultKind::HomingNoBit12: d.set_homing_no_bit12(true); break;
    case ScriptedFaultKind::HomingError: d.set_homing_error_after(0); break;
  }
}

void FaultSchedule::undo(Item& it) noexcept {
  SimDrive& d = *it.drive;
  switch (it.f.kind) {
    case ScriptedFaultKind::Emcy: d.clear_fault_condition(); break;
    case ScriptedFaultKind::FollowingError: d.set_position_error(false); break;
    case ScriptedFaultKind::HeartbeatStop: d.set_heartbeat(true); break;
    case ScriptedFaultKind::Silence: d.set_silent(false); break;
    case ScriptedFaultKind::ShortTpdo: d.set_short_tpdo(false); break;
    case ScriptedFaultKind::PowerStageLoss: d.set_power_stage(true); break;
    case ScriptedFaultKind::HomingNoSwitch: d.set_homing_no_switch(false); break;
    case ScriptedFaultKind::HomingNoBit12: d.set_homing_no_bit12(false); break;
    case ScriptedFaultKind::HomingError: d.set_homing_error_after(-1); break;
    default: break;
  }
}

void FaultSchedule::tick(double t, can::Nanos now, const std::function<void(const std::string&)>& report) {
  for (Item& it : items_) {
    if (!it.applied) {
      const bool due = it.f.at >= 0 ? t >= it.f.at
                                    : static_cast<std::int64_t>(it.drive->last_sync().count) >= it.f.cycle;
      if (!due) continue;
      apply(it, now);
      it.applied = true;
      it.applied_at = t;
      if (report) {
        std::string what = to_string(it.f.kind);
        if (it.f.kind == ScriptedFaultKind::Emcy || it.f.kind == ScriptedFaultKind::Warning)
          what += fmt::format(" 0x{:04X}", it.f.code);
        if (it.f.duration > 0) what += fmt::format(" for {} s", it.f.duration);
        report(fmt::format("t={:.3f} s node {}: {} (line {})", t, it.f.node, what, it.f.line));
      }
      if (!(it.f.duration > 0) || !undoable(it.f.kind, it.f.persistent)) it.undone = true;
    } else if (!it.undone && t >= it.applied_at + it.f.duration) {
      undo(it);
      it.undone = true;
      if (report) report(fmt::format("t={:.3f} s node {}: {} over", t, it.f.node, to_string(it.f.kind)));
    }
  }
}

bool FaultSchedule::finished() const noexcept {
  for (const Item& it : items_)
    if (!it.undone) return false;
  return true;
}

}  // namespace lindelta::sim
