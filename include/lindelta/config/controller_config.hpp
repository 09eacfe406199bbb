// Everything config/lindelta.yaml says beyond the URDF, composed from the
// layers' own config types. Plain data; the loader (config/load.hpp) fills it
// and checks every key with file and line; each layer validates its own part.
#pragma once
#include <array>
#include <string>

#include "lindelta/canopen/master_config.hpp"
#include "lindelta/control/following_error.hpp"
#include "lindelta/control/gains.hpp"
#include "lindelta/controller/cycle_config.hpp"
#include "lindelta/controller/lifecycle_config.hpp"
#include "lindelta/trajectory/limits.hpp"
#include "lindelta/model/types.hpp"
#include "lindelta/sim/plant_config.hpp"

namespace lindelta {

using canopen::DriveMode;

// manual: the jog of `lindelta_ctrl serve` (docs/serve.md: Jog).
struct ManualConfig {
  double max_speed = 0.25;    // [m/s] platform speed cap (ISO 10218-1 reduced speed)
  double deadman = 0.2;       // [s] a jog not renewed within this stops
  double acceleration = 3.0;  // [m/s²] per axis
  double jerk = 60.0;         // [m/s³] per axis
};

// serve: the resident controller's own settings (docs/serve.md).
struct ServeConfig {
  double override_ramp = 0.5;  // [s] an override ramp by a factor of 1
  double stop_ramp = 0.25;     // [s] a stop on the path from factor 1
  int queue = 64;              // jobs waiting at most
  int max_connections = 16;
  bool read_only_without_token = false;
  double record_file_mb = 64;  // run.csv rotated past this many MiB
  int record_files = 16;       // run.csv files kept
};

struct ControllerConfig {
  std::string config_path;  // the YAML file this came from
  std::string urdf_path;    // resolved against the YAML file's folder
  double cycle_rate = 1000.0;  // [Hz]
  DriveMode mode = DriveMode::Csp;
  std::array<canopen::AxisConfig, 3> axis{};  // pulley_radius = the robot's drive[i].r
  ControlGains gains;
  MotionLimits limits;
  FollowingErrorLimit following_error;  // CST supervision by the controller (CSP: the drive's own)
  // [m/s] measured slider speed supervision; 0: kOverspeedFactor × limits.max_velocity.
  double overspeed = 0;
  controller::LifecycleConfig lifecycle;
  canopen::BusConfig bus;
  canopen::QuickStopConfig quick_stop;  // drives: quick_stop_option, quick_stop_deceleration
  canopen::EmcyPolicy emcy;             // drives: emcy_stop_register, emcy_stop_classes
  bool reset_faults = false;            // reset a fault found at bring-up (else refuse the drive)
  canopen::HomingConfig homing;         // homing: speeds, acceleration, timeout, jump speed (method, offset: axis[i])
  sim::PlantConfig sim;
  ManualConfig manual;
  ServeConfig serve;
};

// Planned motions keep limits.max_velocity; the measured speed may exceed it by
// tracking and by the estimator's noise, not by this much.
inline constexpr double kOverspeedFactor = 1.25;

// The torque any commanded motion may ask of motor i: min(axis max_torque,
// limits.max_torque[i]) (what the cycle clamps to, and what plans keep).
Vec3 torque_limit(const ControllerConfig& c) noexcept;
// The config's limits with that torque: what every plan and check keeps.
MotionLimits motion_limits(const ControllerConfig& c) noexcept;

// The master's part: mode, rate, bus, the three axes, quick stop, EMCY policy, fault reset.
canopen::MasterConfig master_config(const ControllerConfig& c);
// The cycle's part: rate, torque limit, supervision (overspeed, following error), lifecycle.
controller::CycleConfig cycle_config(const ControllerConfig& c);

}  // namespace lindelta
