// What the cycle itself needs to know (the master has canopen::MasterConfig):
// its rate, the torque it may command, what it supervises, and how its
// lifecycle walks. Plain data; validate() names the field.
#pragma once
#include <limits>

#include "lindelta/control/following_error.hpp"
#include "lindelta/controller/lifecycle_config.hpp"
#include "lindelta/model/types.hpp"

namespace lindelta::controller {

struct CycleConfig {
  double cycle_rate = 1000.0;  // [Hz]
  // Per motor [N·m]: every command is clamped to it (and plans keep it).
  Vec3 torque_limit = Vec3::Constant(std::numeric_limits<double>::infinity());
  // [m/s] a measured slider speed above this while the drives are enabled is a
  // fault (quick stop): a law that chatters or a plant that runs away.
  double overspeed = std::numeric_limits<double>::infinity();
  // The controller's own following-error supervision, for laws whose drives do
  // not watch it (CST: the drive only applies torque; a CSP drive has 0x6065/0x6066).
  FollowingErrorLimit following_error;
  LifecycleConfig lifecycle;
};

// Throws std::invalid_argument naming the field.
void validate(const CycleConfig& config);

}  // namespace lindelta::controller
