#include "lindelta/config/controller_config.hpp"

#include <algorithm>

namespace lindelta {

Vec3 torque_limit(const ControllerConfig& c) noexcept {
  Vec3 t;
  for (int i = 0; i < kAxes; ++i) t[i] = std::min(c.axis[static_cast<std::size_t>(i)].max_torque, c.limits.max_torque[i]);
  return t;
}

MotionLimits motion_limits(const ControllerConfig& c) noexcept {
  MotionLimits l = c.limits;
  l.max_torque = torque_limit(c);
  return l;
}

canopen::MasterConfig master_config(const ControllerConfig& c) {
  canopen::MasterConfig m;
  m.mode = c.mode;
  m.cycle_rate = c.cycle_rate;
  m.bus = c.bus;
  m.axes.assign(c.axis.begin(), c.axis.end());
  m.quick_stop = c.quick_stop;
  m.emcy = c.emcy;
  m.reset_faults = c.reset_faults;
  m.homing = c.homing;
  return m;
}

controller::CycleConfig cycle_config(const ControllerConfig& c) {
  controller::CycleConfig k;
  k.cycle_rate = c.cycle_rate;
  k.torque_limit = torque_limit(c);
  k.overspeed = c.overspeed > 0 ? c.overspeed : kOverspeedFactor * c.limits.max_velocity;
  k.following_error = c.following_error;
  k.lifecycle = c.lifecycle;
  return k;
}

}  // namespace lindelta
