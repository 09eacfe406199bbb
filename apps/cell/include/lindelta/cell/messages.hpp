// What crosses between the cell's non-real-time threads and the control
// cycle, by value through lock-free SPSC rings (rt::SpscRing): commands in,
// events and snapshots out. Plain data, fixed size: the cycle copies them and
// allocates nothing. A planned part of a job travels as a pointer the planner
// allocated; the cycle hands it back through a ring to be freed off the cycle.
#pragma once
#include <array>
#include <cstdint>
#include <limits>

#include "lindelta/cell/group_state.hpp"
#include "lindelta/model/types.hpp"
#include "lindelta/trajectory/trajectory.hpp"

namespace lindelta::cell {

enum class JobKind : std::uint8_t { Move, PickPlace };
const char* to_string(JobKind k) noexcept;  // "move", "pick_place"

enum class Outcome : std::uint8_t { Reached, Stopped, Cancelled, Faulted };
const char* to_string(Outcome o) noexcept;  // "reached", ...

// One planned part of a job (a pick-and-place has two: to the pick, then the carry).
struct Part {
  const Trajectory* motion = nullptr;  // owned by whoever holds the Part
  std::uint64_t job = 0;
  std::uint64_t epoch = 0;  // the stop epoch it was planned in: older ones are dropped
  double payload = 0;       // [kg] the model's payload while this part runs
  Vec3 target = Vec3::Zero();  // where the job ends
  JobKind kind = JobKind::Move;
  bool first = true, last = true;
};

enum class CommandKind : std::uint8_t { Enable, Disable, Stop, Reset, Override, Jog, JogStop, QuickStop, Home };

struct Command {
  CommandKind kind = CommandKind::Stop;
  double value = 0;             // Override: the factor
  Vec3 velocity = Vec3::Zero(); // Jog [m/s]
  std::int64_t until_ns = 0;    // Jog: the dead-man's deadline (CLOCK_MONOTONIC)
  std::uint64_t epoch = 0;      // Stop, Disable: the epoch from now on
};

enum class EventKind : std::uint8_t { State, Started, Done, Fault, Grasp };

struct CellEvent {
  EventKind kind = EventKind::State;
  std::uint64_t cycle = 0;      // the cycle it happened in: the snapshot of that cycle comes after it
  GroupState state = GroupState::Disabled, previous = GroupState::Disabled;
  const char* cause = "";       // static text
  std::uint8_t mode = 0;        // State: 0 nothing moves, 1 a job (auto), 2 a jog
  std::uint64_t job = 0;
  JobKind job_kind = JobKind::Move;
  Outcome outcome = Outcome::Reached;
  Vec3 target = Vec3::Zero(), at = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  double t = 0;                 // CLOCK_MONOTONIC [s]
  double t_start = -1;          // Done: when the job started (−1: never)
  int node = 0;                 // Fault
  std::uint16_t code = 0;       // Fault: the node's last EMCY code
  char text[256] = {};          // Fault (the lifecycle outcome's text, whole)
};

struct DriveSnapshot {
  int node = 0;
  std::uint16_t statusword = 0;
  std::uint8_t cia402 = 0;      // canopen::Cia402State
  double position = 0, velocity = 0, torque = 0;
  double torque_model = 0, position_ref = 0;  // NaN when nothing is commanded
  bool fault = false;
  bool incremental = false;     // an incremental encoder: homed says whether its position means anything
  bool homed = false;           // incremental: referenced (homed, and not lost since)
  bool reference_lost = false;  // incremental, not homed: it was, and lost it (a reboot, an encoder EMCY, ...)
};

// After every cycle.
struct Snapshot {
  std::uint64_t cycle = 0;
  double t = 0;                  // CLOCK_MONOTONIC [s] of the cycle (wall time, also unpaced)
  GroupState state = GroupState::Disabled;
  bool jogging = false;
  double override_now = 1;
  std::uint64_t job = 0;         // under way, 0 if none
  JobKind job_kind = JobKind::Move;
  Vec3 job_target = Vec3::Zero();
  double job_progress = 0;        // of the running part, [0, 1]
  bool job_first_part = true;    // a pick-and-place's first part (to the pick) runs
  Vec3 platform = Vec3::Zero();  // FK of the measured sliders
  bool platform_ok = false;
  Vec3 ref = Vec3::Zero();       // the record's reference; NaN when none
  Vec3 rest = Vec3::Zero();      // where the target rests when nothing runs: the next job's start
  std::uint64_t rest_seq = 0;    // changes whenever `rest` is set anew (stop, jog end, enable)
  double payload = 0;
  std::int64_t latency_ns = 0;
  std::array<DriveSnapshot, 3> drives{};
};

}  // namespace lindelta::cell
