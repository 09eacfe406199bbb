#include "lindelta/run/sim_fault.hpp"

#include <linux/can/error.h>

#include <cstdlib>
#include <stdexcept>

#include "lindelta/canopen/objects.hpp"
#include "lindelta/canopen/pdo.hpp"
#include "lindelta/canopen/units.hpp"

namespace lindelta::run {

namespace {

constexpr std::uint16_t kOverCurrent = 0x2310;     // EMCY: continuous over-current
constexpr std::uint32_t kWeakTorquePermille = 20;  // 0x6072 while "following" is injected: 2 % of rated
constexpr double kBusOffSeconds = 0.3;             // longer than the drives' consumer heartbeat time
constexpr double kRunaway = 0.005;                 // [m] beyond the end of the controller's travel

constexpr FaultClass kClasses[] = {FaultClass::Emcy,        FaultClass::HeartbeatLost,  FaultClass::SilentDrive,
                                   FaultClass::ShortTpdo,   FaultClass::FollowingError, FaultClass::BusOff,
                                   FaultClass::Workspace,   FaultClass::Signal};
constexpr FaultPhase kPhases[] = {FaultPhase::BringUp, FaultPhase::Enabling, FaultPhase::Approach, FaultPhase::Path,
                                  FaultPhase::Stop};

can::Frame error_frame(std::uint32_t cls) {
  can::Frame f;
  f.error = true;
  f.id = cls;
  f.len = 8;
  return f;
}

}  // namespace

const char* to_string(FaultClass c) noexcept {
  switch (c) {
    case FaultClass::Emcy: return "emcy";
    case FaultClass::HeartbeatLost: return "heartbeat";
    case FaultClass::SilentDrive: return "silent";
    case FaultClass::ShortTpdo: return "short-tpdo";
    case FaultClass::FollowingError: return "following";
    case FaultClass::BusOff: return "bus-off";
    case FaultClass::Workspace: return "workspace";
    case FaultClass::Signal: return "signal";
  }
  return "?";
}

const char* to_string(FaultPhase p) noexcept {
  switch (p) {
    case FaultPhase::BringUp: return "bring-up";
    case FaultPhase::Enabling: return "enabling";
    case FaultPhase::Approach: return "approach";
    case FaultPhase::Path: return "path";
    case FaultPhase::Stop: return "stop";
  }
  return "?";
}

SimFault parse_sim_fault(const std::string& spec) {
  const auto bad = [&](const std::string& why) {
    std::string classes, phases;
    for (FaultClass c : kClasses) classes += std::string(classes.empty() ? "" : ", ") + to_string(c);
    for (FaultPhase p : kPhases) phases += std::string(phases.empty() ? "" : ", ") + to_string(p);
    return std::invalid_argument("--sim-fault '" + spec + "': " + why + " (expected CLASS[:AXIS]@PHASE[+SECONDS]; CLASS: " +
                                 classes + "; AXIS 1..3; PHASE: " + phases + ")");
  };
  SimFault f;
  const std::size_t at = spec.find('@');
  if (at == std::string::npos) throw bad("no @PHASE");
  std::string what = spec.substr(0, at), when = spec.substr(at + 1);
  if (const std::size_t colon = what.find(':'); colon != std::string::npos) {
    const std::string axis = what.substr(colon + 1);
    if (axis != "1" && axis != "2" && axis != "3") throw bad("axis '" + axis + "' is not 1, 2 or 3");
    f.axis = axis[0] - '1';
    what.resize(colon);
  }
  if (const std::size_t plus = when.find('+'); plus != std::string::npos) {
    const std::string s = when.substr(plus + 1);
    char* end = nullptr;
    f.after = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !(f.after >= 0) || f.after > 1e4) throw bad("delay '" + s + "' is not a number of seconds >= 0");
    when.resize(plus);
  }
  bool found = false;
  for (FaultClass c : kClasses)
    if (what == to_string(c)) f.what = c, found = true;
  if (!found) throw bad("unknown class '" + what + "'");
  found = false;
  for (FaultPhase p : kPhases)
    if (when == to_string(p)) f.when = p, found = true;
  if (!found) throw bad("unknown phase '" + when + "'");
  return f;
}

bool FaultInjector::in_phase(LifecycleState state, Segment segment) const noexcept {
  switch (f_.when) {
    case FaultPhase::BringUp: return state == LifecycleState::Configured || state == LifecycleState::Ready;
    case FaultPhase::Enabling: return state == LifecycleState::Enabling;
    case FaultPhase::Approach: return state == LifecycleState::Moving && segment == Segment::Approach;
    case FaultPhase::Path: return state == LifecycleState::Moving && segment == Segment::Path;
    case FaultPhase::Stop: return state == LifecycleState::Moving && segment == Segment::Stop;
  }
  return false;
}

bool FaultInjector::tick(sim::Rig& rig, std::uint64_t cycle, LifecycleState state, Segment segment) noexcept {
  if (injected_) {
    // Undo what is temporary: the bus comes back, the torque limit once the stop has begun.
    const bool stop_begun = state == LifecycleState::Stopping || state == LifecycleState::Disabling || is_final(state);
    if (!undone_ && f_.what == FaultClass::BusOff && cycle >= undo_at_) {
      for (int i = 0; i < 3; ++i) rig.drive(i).set_silent(false);
      rig.master_endpoint().deliver(error_frame(CAN_ERR_RESTARTED));
      undone_ = true;
    } else if (!undone_ && f_.what == FaultClass::FollowingError && stop_begun) {
      rig.drive(f_.axis).write(canopen::od::max_torque, 0, static_cast<std::uint32_t>(undo_at_));
      undone_ = true;
    }
    return false;
  }
  if (!in_phase(state, segment)) return false;
  if (!phase_start_) phase_start_ = cycle;
  if (static_cast<double>(cycle - phase_start_) * period_ < f_.after - 1e-12) return false;
  injected_ = cycle;
  sim::SimDrive& d = rig.drive(f_.axis);
  switch (f_.what) {
    case FaultClass::Emcy: d.inject_fault(kOverCurrent); break;
    case FaultClass::HeartbeatLost: d.set_heartbeat(false); break;
    case FaultClass::SilentDrive: d.set_silent(true); break;
    case FaultClass::ShortTpdo: d.set_short_tpdo(true); break;
    case FaultClass::FollowingError: {
      std::uint32_t original = 0;
      d.read(canopen::od::max_torque, 0, original);
      undo_at_ = original;  // the value to restore
      d.write(canopen::od::max_torque, 0, kWeakTorquePermille);
      break;
    }
    case FaultClass::BusOff:
      rig.master_endpoint().deliver(error_frame(CAN_ERR_BUSOFF));
      for (int i = 0; i < 3; ++i) rig.drive(i).set_silent(true);
      undo_at_ = cycle + static_cast<std::uint64_t>(kBusOffSeconds / period_);
      break;
    case FaultClass::Workspace: {
      // Queued after the drive's own TPDO of this SYNC: the master reads this one last.
      const canopen::AxisScaling sc{axis_.counts_per_rev, axis_.pulley_radius, axis_.polarity, axis_.home_offset,
                                    axis_.rated_torque};
      can::Frame f = can::make_frame(canopen::cob::tpdo1 + d.node(), 8);
      canopen::put_le(&f.data[0], d.last_sync().statusword, 2);
      canopen::put_le(&f.data[2], static_cast<std::uint32_t>(sc.to_counts(travel_end_ + kRunaway)), 4);
      canopen::put_le(&f.data[6], static_cast<std::uint16_t>(d.last_sync().torque), 2);
      rig.master_endpoint().deliver(f);
      break;
    }
    case FaultClass::Signal: break;  // the caller's
  }
  return true;
}

}  // namespace lindelta::run
