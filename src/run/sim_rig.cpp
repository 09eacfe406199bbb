#include "lindelta/run/sim_rig.hpp"

#include <fmt/format.h>

#include <chrono>
#include <stdexcept>

#include "lindelta/dynamics.hpp"
#include "lindelta/kinematics.hpp"

namespace lindelta::run {

sim::DriveParams sim_drive_params(const Robot& robot, const ControllerConfig& cfg, int axis, const Vec3& d) {
  const AxisConfig& ax = cfg.axis[axis];
  sim::DriveParams p;
  p.node = static_cast<std::uint8_t>(ax.node_id);
  p.counts_per_rev = ax.counts_per_rev;
  p.rated_torque = ax.rated_torque;
  p.max_torque = ax.max_torque;
  // A real drive is tuned to its load: the reflected inertia M_ii · r (θ = d / r).
  Data data;
  joint_state(robot, data, d, Vec3::Zero());
  mass_matrix(robot, data);
  p.inertia = data.M(axis, axis) * robot.drive[axis].r;
  return p;
}

SimRig::SimRig(const Robot& model, const ControllerConfig& cfg, const Vec3& start_pose) {
  Data data;
  const Status st = inverse_kinematics(model, data, start_pose);
  if (st != Status::Ok)
    throw std::invalid_argument(fmt::format("simulated robot: start pose ({}, {}, {}) m: {}", start_pose.x(),
                                            start_pose.y(), start_pose.z(), to_string(st)));
  const Vec3 d = data.d;
  master_ = &hub_.endpoint("master");
  for (int i = 0; i < 3; ++i)
    drives_[i] = std::make_unique<sim::SimDrive>(hub_.endpoint(fmt::format("drive{}", i + 1)),
                                                 sim_drive_params(model, cfg, i, d));
  plant_ = std::make_unique<sim::RobotPlant>(model, cfg.sim, cfg.axis);
  plant_->reset(d, ptrs());
  // While the master waits for an answer during set-up, the drives answer; the
  // robot stands still (brakes on) until the cycle runs.
  hub_.set_idle([this] {
    for (auto& dr : drives_) dr->process(hub_.now());
  });
  for (auto& dr : drives_) dr->power_on(hub_.now());
}

Status SimRig::advance(double period) noexcept {
  for (auto& dr : drives_) dr->process(hub_.now());
  const Status st = plant_->step(ptrs(), period);
  hub_.advance(std::chrono::nanoseconds(static_cast<std::int64_t>(period * 1e9 + 0.5)));
  return st;
}

}  // namespace lindelta::run
