// What one control cycle saw and did: the measured state, the reference, the
// command, the model torque beside the measured one (the paper's load-test
// row). The controller fills one per cycle (Controller::record()); the caller
// decides what to keep (lindelta_ctrl pushes it to a lock-free ring that a
// logger thread writes to run.csv).
//
// Words: the lifecycle has *states* (lifecycle.hpp); a row belongs to a
// *segment* of the commanded motion (below); a job is a list of *moves*, and
// `move` is the index of the one under way.
#pragma once
#include <array>
#include <cstdint>
#include <limits>

#include "lindelta/model/types.hpp"

namespace lindelta::controller {

// Which part of the commanded motion a cycle belongs to.
enum class Segment : std::uint8_t {
  Hold,      // enabled, holding before the motion starts
  Approach,  // from where the robot stood to the path's start
  Path,      // the path (or job) itself
  Stop,      // the planned stop after the path
  Halt,      // after the motion: holding its end, or the stop to standstill and power off
  Fault,     // a quick stop (fault or operator)
  Homing,    // finding the drives' references (nothing commanded by the controller)
};
const char* to_string(Segment s) noexcept;

// "No value" in a record (nothing commanded this cycle): written as an empty field.
inline constexpr double none = std::numeric_limits<double>::quiet_NaN();

struct CycleRecord {
  std::uint64_t cycle = 0;
  double t = 0;                     // motion time [s] the measured state describes (0 = start of the approach)
  Segment segment = Segment::Hold;
  Vec3 ref = Vec3::Constant(none);       // reference platform position
  Vec3 d_ref = Vec3::Constant(none);     // reference slider positions
  Vec3 d = Vec3::Zero();                 // measured slider positions (TPDO, sampled at t)
  Vec3 tau_cmd = Vec3::Constant(none);   // commanded torque (CST target, CSP offset); none while nothing is commanded
  Vec3 tau_model = Vec3::Constant(none); // model torque of the reference over the interval the drive measured
  Vec3 tau_meas = Vec3::Zero();          // measured torque (TPDO 0x6077)
  std::array<std::uint16_t, 3> statusword{};
  std::int64_t latency_ns = 0;      // wake-up latency of this cycle (the caller's)
  std::int32_t move = -1;           // the move of the job under way, -1 if none
  // A simulated machine's true slider positions at the instant d was sampled
  // (sim::Rig::sampled_d(); filled by the caller, none on a real bus).
  Vec3 true_d = Vec3::Constant(none);
};

}  // namespace lindelta::controller
