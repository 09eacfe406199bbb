// What the controller needs beyond the URDF (config/lindelta.yaml). Plain data;
// the loader (lindelta/config/load.hpp) fills and validates it.
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include "lindelta/model/types.hpp"

namespace lindelta {

enum class DriveMode : std::uint8_t { Csp, Cst };  // CiA 402 modes 8 and 10

// One servo axis at the CANopen edge (units are converted only there).
struct AxisConfig {
  int node_id = 0;                // CANopen node id, 1..127
  double counts_per_rev = 0;      // encoder counts per motor revolution
  int polarity = 1;               // +1: +counts moves the slider along +s_i; -1: reversed
  double home_offset = 0;         // slider position d [m] at encoder count 0
  double rated_torque = 0;        // [N·m], expected 0x6076 of the drive
  double max_torque = 0;          // [N·m], commanded torque is clamped to this
};

struct ControlGains {
  Vec3 kp = Vec3::Constant(2500.0);  // [1/s²] computed-torque position gain
  Vec3 kd = Vec3::Constant(100.0);   // [1/s]  computed-torque velocity gain
};

struct MotionLimits {
  double max_velocity = 1.0;      // per-slider speed [m/s]
  double max_acceleration = 30.0; // per-slider acceleration [m/s²]
  double max_torque = 2.0;        // per-motor torque of any commanded path [N·m]
  double approach_speed = 0.05;   // platform speed of the move to a path's start [m/s]
};

struct BusConfig {
  std::string interface = "vcan0";  // SocketCAN interface for --bus other than sim
  int bitrate = 1000000;            // [bit/s], for the bus budget
  double sdo_timeout = 0.5;         // [s] per SDO request; real drives answer late
  double boot_timeout = 5.0;        // [s] waiting for boot-up after NMT reset
  double heartbeat_period = 0.05;   // [s] producer time written to each drive's 0x1017
  double heartbeat_timeout = 0.15;  // [s] master's consumer time per node
  int pdo_timeout_cycles = 3;       // SYNCs without a drive's TPDO before it counts as lost
};

// The simulated robot: how "measured" differs from "theoretical".
struct SimConfig {
  double mass_mismatch = 0.0;    // relative error of the plant's masses vs the model (0.05 = +5 %)
  bool friction = false;         // plant uses the drives' friction even when the model has none
  double friction_coulomb = 0.0; // [N·m] plant friction when `friction` is on
  double friction_viscous = 0.0; // [N·m·s/rad]
  double torque_noise = 0.0;     // [N·m] standard deviation of the torque sensor
  int substeps = 10;             // plant integration steps per control cycle
  unsigned seed = 1;
};

struct ControllerConfig {
  std::string config_path;  // the YAML file this came from
  std::string urdf_path;    // resolved against the YAML file's folder
  double cycle_rate = 1000.0;  // [Hz]
  DriveMode mode = DriveMode::Csp;
  std::array<AxisConfig, 3> axis{};
  ControlGains gains;
  MotionLimits limits;
  BusConfig bus;
  SimConfig sim;
};

}  // namespace lindelta
