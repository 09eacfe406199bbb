// Fault injection on the simulated bus (`lindelta_ctrl run --bus sim
// --sim-fault SPEC`, and the tests): one fault of a class, on one axis, at a
// phase of the run. Each class is made the way it happens on a machine:
//   emcy       the drive faults with EMCY 0x2310 (continuous over-current)
//   heartbeat  the drive stops sending its heartbeat (PDOs continue)
//   silent     the drive stops sending and receiving anything (it faults on
//              its own when the master's heartbeat stays away)
//   short-tpdo the drive's TPDO arrives one byte short
//   following  the drive's torque limit (0x6072) drops to 2 % of rated until
//              the stop begins: the axis sags under gravity
//   bus-off    the master's controller reports bus-off and the bus carries
//              nothing for 0.3 s (the drives fault on the lost heartbeat),
//              then the controller restarts
//   workspace  one TPDO of the axis reports a position 5 mm beyond the upper
//              end of the controller's travel (an encoder glitch: the
//              measured state leaves the workspace; the machine does not move)
//   signal     SIGINT, sent to this process by itself (the caller's part)
// Phases: bring-up (the first cycle with the bus operational, before any
// drive is enabled), enabling (its first cycle), approach, path and stop (the
// motion's segments). `+S` delays the fault S seconds into the phase.
#pragma once
#include <cstdint>
#include <string>

#include "lindelta/canopen/master_config.hpp"
#include "lindelta/controller/cycle_record.hpp"
#include "lindelta/controller/lifecycle.hpp"
#include "lindelta/sim/rig.hpp"

namespace lindelta::run {

using controller::LifecycleState;
using controller::Segment;

enum class FaultClass : std::uint8_t { Emcy, HeartbeatLost, SilentDrive, ShortTpdo, FollowingError, BusOff, Workspace, Signal };
enum class FaultPhase : std::uint8_t { BringUp, Enabling, Approach, Path, Stop };
const char* to_string(FaultClass c) noexcept;
const char* to_string(FaultPhase p) noexcept;

struct SimFault {
  FaultClass what = FaultClass::Emcy;
  FaultPhase when = FaultPhase::Path;
  int axis = 0;       // 0..2 (node of axes[axis])
  double after = 0;   // [s] into the phase
};

// "CLASS[:AXIS]@PHASE[+SECONDS]", e.g. "emcy:2@path+0.5" (AXIS 1..3, default 1).
// Throws std::invalid_argument naming what is wrong and what is allowed.
SimFault parse_sim_fault(const std::string& spec);

// Applies a SimFault once its phase has lasted `after`, and undoes what is
// temporary (the bus-off, the torque limit) later. Call once per cycle.
class FaultInjector {
 public:
  // `travel_end`: the upper end of the controller's travel of the faulty axis
  // [m]; `axis`: its units at the CANopen edge (to encode the glitched TPDO).
  FaultInjector(const SimFault& fault, double period, double travel_end, const canopen::AxisConfig& axis) noexcept
      : f_(fault), period_(period), travel_end_(travel_end), axis_(axis) {}
  // True in the cycle the fault is injected. For Signal the caller sends it.
  bool tick(sim::Rig& rig, std::uint64_t cycle, LifecycleState state, Segment segment) noexcept;
  std::uint64_t injected_cycle() const noexcept { return injected_; }  // 0: not yet
  const SimFault& fault() const noexcept { return f_; }

 private:
  bool in_phase(LifecycleState state, Segment segment) const noexcept;
  SimFault f_;
  double period_, travel_end_;
  canopen::AxisConfig axis_;
  std::uint64_t phase_start_ = 0, injected_ = 0, undo_at_ = 0;
  bool undone_ = false;
};

}  // namespace lindelta::run
