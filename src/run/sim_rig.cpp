#include "lindelta/run/sim_rig.hpp"

#include <fmt/format.h>

#include <chrono>
#include <thread>
#include <stdexcept>

#include "lindelta/model/kinematics.hpp"
#include "lindelta/sim/make_plant.hpp"

namespace lindelta::run {

SimRig::SimRig(const Robot& model, const ControllerConfig& cfg, const Vec3& start_pose) {
  // Where the machine stands and what its drives are tuned to are the plant's.
  const Robot machine = sim::plant_robot(model, cfg.sim);
  Data data;
  const Status st = inverse_kinematics(machine, data, start_pose);
  if (st != Status::Ok)
    throw std::invalid_argument(fmt::format("simulated robot: start pose ({}, {}, {}) m: {}", start_pose.x(),
                                            start_pose.y(), start_pose.z(), to_string(st)));
  const Vec3 d = data.d;
  master_ = &hub_.endpoint("master");
  // The bank answers while the master waits during set-up; the robot stands
  // still (brakes on) until the cycle runs.
  bank_ = std::make_unique<sim::DriveBank>(hub_, sim::robot_drive_params(cfg.axis, machine, d, cfg.sim.drives));
  plant_ = sim::make_plant(model, cfg.sim, cfg.axis, cfg.urdf_path);  // sim.engine
  plant_->reset(d, ptrs());
  bank_->power_on();
}

void SimRig::slow_setup(double sdo_delay, bool real_time) {
  const auto delay = std::chrono::nanoseconds(static_cast<std::int64_t>(sdo_delay * 1e9 + 0.5));
  for (int i = 0; i < 3; ++i) drive(i).set_sdo_delay(delay);
  if (!real_time) return;
  const auto wall0 = std::chrono::steady_clock::now();
  const can::Nanos virt0 = hub_.now();
  hub_.set_idle([this, wall0, virt0] {
    bank_->process(hub_.now());
    std::this_thread::sleep_until(wall0 + (hub_.now() - virt0));
  });
}

Status SimRig::advance(double period) noexcept {
  bank_->process(hub_.now());
  const Status st = plant_->step(ptrs(), period);
  hub_.advance(std::chrono::nanoseconds(static_cast<std::int64_t>(period * 1e9 + 0.5)));
  return st;
}

}  // namespace lindelta::run
