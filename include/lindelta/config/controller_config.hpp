// Everything config/lindelta.yaml says beyond the URDF, composed from the
// layers' own config types. Plain data; the loader (config/load.hpp) fills it
// and checks every key with file and line; each layer validates its own part.
#pragma once
#include <array>
#include <string>

#include "lindelta/canopen/master_config.hpp"
#include "lindelta/control/following_error.hpp"
#include "lindelta/control/gains.hpp"
#include "lindelta/control/limits.hpp"
#include "lindelta/controller/cycle_config.hpp"
#include "lindelta/controller/lifecycle_config.hpp"
#include "lindelta/model/types.hpp"
#include "lindelta/sim/plant_config.hpp"

namespace lindelta {

using canopen::DriveMode;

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
};

// Planned motions keep limits.max_velocity; the measured speed may exceed it by
// tracking and by the estimator's noise, not by this much.
inline constexpr double kOverspeedFactor = 1.25;

// The torque any commanded motion may ask of motor i: min(axis max_torque,
// limits.max_torque) (what the cycle clamps to, and what plans keep).
Vec3 torque_limit(const ControllerConfig& c) noexcept;

// The master's part: mode, rate, bus, the three axes, quick stop, EMCY policy, fault reset.
canopen::MasterConfig master_config(const ControllerConfig& c);
// The cycle's part: rate, torque limit, supervision (overspeed, following error), lifecycle.
controller::CycleConfig cycle_config(const ControllerConfig& c);

}  // namespace lindelta
