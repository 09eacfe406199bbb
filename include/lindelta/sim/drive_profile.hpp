// How a simulated drive behaves where real servo drives differ from an ideal
// one: its timing, the rules it enforces, how it stops. The defaults are a
// typical commercial servo's; two named profiles:
//   strict()  every rule with realistic timing (what the master must cope with);
//   lenient() no timing-dependent rule and instant answers (for runs where the
//             master's timing is the host's, e.g. a qemu guest), communication
//             errors leaving the NMT state alone (0x1029:1 = 1).
// Both are CiA 301 / 402 conformant configurations of the same drive.
// docs/simulated-drives.md describes each field's effect.
#pragma once
#include <cstdint>
#include <string_view>

namespace lindelta::sim {

struct DriveProfile {
  // Timing.
  double boot_time = 1.0;              // [s] power-on or NMT reset to the boot-up message
  double sdo_latency = 0.005;          // [s] before every SDO answer
  double mode_switch_latency = 0.02;   // [s] before 0x6061 shows a newly written 0x6060
  bool refuse_mode_switch_enabled = true;  // a 0x6060 write in Operation enabled aborts 0x08000022

  // Following error (CSP): more than 0x6065 counts off the target for 0x6066 ms.
  std::uint32_t following_error_window = 20000;  // [counts] 0x6065 (statusword bit 13 beyond it)
  std::uint16_t following_error_time = 10;       // [ms] 0x6066
  bool following_error_fault = true;             // then a fault, EMCY 0x8611 (false: bit 13 only)

  // Communication errors: the master's heartbeat lost (EMCY 0x8130), SYNC lost
  // (no SYNC for 3 expected periods while operational, EMCY 0x8700), leaving
  // Operational with the motor driven (EMCY 0x8100).
  std::uint8_t error_behaviour = 0;   // 0x1029:1 on heartbeat or SYNC loss: 0 pre-operational, 1 no change, 2 stopped
  std::int16_t abort_connection = 1;  // 0x6007: 0 nothing, 1 fault, 2 disable voltage, 3 quick stop
  bool sync_loss = true;              // watch the SYNC
  bool leave_operational = true;      // leaving Operational while driving the motor is an abort connection
  // The SYNC period seen (5 periods in a row off by more than 10 %) disagrees
  // with 0x60C2 while the motor is driven in CSP / CST: fault, EMCY 0x6320.
  bool sync_mismatch_fault = true;

  // Stopping (0x605A / 0x605D / 0x605E; decelerations 0x6084 / 0x6085 on the
  // motor shaft, stored in counts/s²): a ramp to zero speed, then the position
  // held against the load; 0 = coast (the motor is let go).
  std::int16_t quick_stop_option = 2;      // 0x605A: 1-4 stop, then switch on disabled; 5-8 stop and stay
  std::int16_t halt_option = 1;            // 0x605D: 1 slow-down ramp, 2 quick-stop ramp, 3-4 torque limit
  std::int16_t fault_reaction_option = 2;  // 0x605E: 0 coast, 1 slow-down ramp, 2 quick-stop ramp, 3-4 torque limit
  double quick_stop_deceleration = 10000;  // [rad/s²] 0x6085 (more than the torque allows: at the torque limit)
  double profile_deceleration = 5000;      // [rad/s²] 0x6084, the slow-down ramp
  double standstill_velocity = 0.01;       // [rad/s] a stop is complete below this ...
  double standstill_time = 0.01;           // [s] ... for this long
  // Holding brake: closes when the drive stops driving the motor. Disabled at
  // standstill, the drive holds the position until the brake holds; disabled
  // while moving (or by a coast option), the motor runs free until then.
  bool holding_brake = true;
  double brake_engage_delay = 0.05;  // [s]

  static DriveProfile strict() noexcept { return {}; }
  static DriveProfile lenient() noexcept;
  // "strict" or "lenient"; false for any other name.
  static bool named(std::string_view name, DriveProfile& out) noexcept;
};

}  // namespace lindelta::sim
