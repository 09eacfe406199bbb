// What the CANopen master needs to know: the bus, the cycle, and per drive its
// node id and the units at this edge (encoder, pulley, polarity, home offset,
// torque). Plain data; validate() is the master's own check (the config loader
// checks the YAML with file and line before this).
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lindelta/canopen/drive_mode.hpp"
#include "lindelta/canopen/emcy.hpp"
#include "lindelta/canopen/homing_config.hpp"

namespace lindelta::canopen {

// What 0x1018 must say (sub 1..4); 0 accepts any value.
struct DriveIdentity {
  std::uint32_t vendor_id = 0;
  std::uint32_t product_code = 0;
  std::uint32_t revision = 0;
  std::uint32_t serial = 0;
};

// One servo axis at the CANopen edge (SI inside lindelta, drive units only here).
struct AxisConfig {
  int node_id = 0;              // CANopen node id, 1..127
  double counts_per_rev = 0;    // encoder counts per motor revolution
  double pulley_radius = 0;     // r [m]: slider metres per motor radian
  int polarity = 1;             // +1: +counts moves the slider along +s_i; -1: reversed
  double home_offset = 0;       // slider position d [m] at encoder count 0 (incremental: once homed)
  EncoderKind encoder = EncoderKind::Absolute;
  std::int8_t homing_method = 21;  // 0x6098 (homing_config.hpp)
  double homing_offset = 0;     // [m] 0x607C: the home position is at d = home_offset + homing_offset
  double rated_torque = 0;      // [N·m], expected 0x6076 of the drive (0: accept the drive's)
  double max_torque = 0;        // [N·m], commanded torque is clamped to this (0: no clamp)
  double heartbeat_timeout = 0; // [s] this node's consumer time; 0: BusConfig::heartbeat_timeout
  DriveIdentity identity{};     // checked at bring-up
};

struct BusConfig {
  std::string interface = "vcan0";  // SocketCAN interface for --bus other than sim
  int bitrate = 1000000;            // [bit/s], for the bus budget
  double sdo_timeout = 0.5;         // [s] per SDO request; real drives answer late
  double boot_timeout = 5.0;        // [s] waiting for boot-up after NMT reset
  double heartbeat_period = 0.05;   // [s] producer time written to each drive's 0x1017
  double heartbeat_timeout = 0.15;  // [s] master's consumer time per node
  int pdo_timeout_cycles = 3;       // SYNCs without a drive's TPDO before it counts as lost
  NmtReset reset = NmtReset::Communication;  // what bring-up sends first (homing_config.hpp)
};

// How every drive stops on a quick stop (CiA 402), written at bring-up and read back.
struct QuickStopConfig {
  // 0x605A quick stop option code: 6 = stop on the quick stop ramp and stay in Quick
  // stop active (the master decides when the power goes off, once it has confirmed
  // standstill); 2 = stop, then Switch on disabled by itself; nullopt: leave the drive's.
  std::optional<std::int16_t> option_code = 6;
  // [m/s²] of the slider, written to 0x6085 in the drive's units (counts/s²) per axis;
  // 0: leave the drive's.
  double deceleration = 0;
};

struct MasterConfig {
  DriveMode mode = DriveMode::Csp;
  double cycle_rate = 1000.0;  // [Hz]
  BusConfig bus;
  std::vector<AxisConfig> axes;
  bool velocity_pdo = false;          // TPDO2 with 0x606C; refused if the bus budget does not fit
  int not_following_cycles = 3;       // bit 12 clear this long while enabled -> not_following
  double fault_reset_timeout = 0.5;   // [s]
  double mode_timeout = 1.0;          // [s] for 0x6061 to confirm the mode
  double rated_torque_tolerance = 0.01;  // relative difference allowed between 0x6076 and the config
  // The master's own heartbeat (every bus.heartbeat_period, from write()), and each
  // drive's consumer 0x1016 set to watch it with bus.heartbeat_timeout: a drive
  // whose controller dies faults instead of holding the last setpoint.
  bool produce_heartbeat = true;
  int master_node = 127;  // the master's node id for its heartbeat (not a drive's)
  QuickStopConfig quick_stop;
  EmcyPolicy emcy;  // which EMCYs make a drive unhealthy; the rest are warnings
  // A drive found in Fault at bring-up: reset it (a real rising edge of bit 7, the
  // cleared 0x603F codes reported in Master::faults_cleared()); false: refuse it
  // (BringUpError DriveInFault with 0x603F).
  bool reset_faults = false;
  HomingConfig homing;  // for the axes with incremental encoders (and home on request)
};

// Throws std::invalid_argument naming the field ("axis 2 (node 3): counts_per_rev must be > 0").
void validate(const MasterConfig& config);

}  // namespace lindelta::canopen
