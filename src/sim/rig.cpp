#include "lindelta/sim/rig.hpp"

#include <fmt/format.h>

#include <chrono>
#include <thread>
#include <stdexcept>

#include "lindelta/model/kinematics.hpp"
#include "lindelta/sim/make_plant.hpp"
#include "lindelta/sim/rail.hpp"

namespace lindelta::sim {

Rig::Rig(const Robot& model, const PlantConfig& sim, const std::array<canopen::AxisConfig, kAxes>& axes,
         const Vec3& start_pose) {
  // Where the machine stands and what its drives are tuned to are the plant's.
  const Robot machine = plant_robot(model, sim);
  const Robot& geometry = sim.machine ? *sim.machine : model;  // its travel before the rails' ends
  const Vec3 d = start_positions(geometry, sim, start_pose);
  master_ = &hub_.endpoint("master");
  // The bank answers while the master waits during set-up; the robot stands
  // still (brakes on) until the cycle runs.
  std::vector<DriveParams> params = robot_drive_params(axes, machine, d, sim.drives);
  fit_rails(params, geometry, sim, axes, /*plant_stops=*/true);
  bank_ = std::make_unique<DriveBank>(hub_, params);
  plant_ = make_plant(model, sim, axes, sim.machine_urdf);  // sim.engine
  plant_->reset(d, ptrs());
  sampled_ = d;
  bank_->power_on();  // an incremental encoder counts from here
}

void Rig::slow_setup(double sdo_delay, bool real_time) {
  const auto delay = std::chrono::nanoseconds(static_cast<std::int64_t>(sdo_delay * 1e9 + 0.5));
  for (int i = 0; i < kAxes; ++i) drive(i).set_sdo_delay(delay);
  if (!real_time) return;
  const auto wall0 = std::chrono::steady_clock::now();
  const can::Nanos virt0 = hub_.now();
  hub_.set_idle([this, wall0, virt0] {
    bank_->process(hub_.now());
    std::this_thread::sleep_until(wall0 + (hub_.now() - virt0));
  });
}

Status Rig::advance(double period) noexcept {
  sampled_ = plant_->d();  // what the drives sample at the SYNC they take now
  bank_->process(hub_.now());
  const Status st = plant_->step(ptrs(), period);
  hub_.advance(std::chrono::nanoseconds(static_cast<std::int64_t>(period * 1e9 + 0.5)));
  return st;
}

}  // namespace lindelta::sim
