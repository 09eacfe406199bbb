// The simulated robot on an in-process bus: three simulated CiA 402 drives
// coupled to the robot plant. A master talks to it through master_bus()
// exactly as it would to real drives on SocketCAN; between two cycles the
// caller lets it move on (advance).
//
//   sim::Rig rig(robot, plant_config, axes, start_pose);
//   Controller c(robot, rig.master_bus(), ...);
//   per cycle:  c.read(rig.now()); c.update(rig.now()); c.write(rig.now()); rig.advance(T);
#pragma once
#include <array>
#include <memory>

#include "lindelta/can/inproc_bus.hpp"
#include "lindelta/canopen/master_config.hpp"
#include "lindelta/model/robot.hpp"
#include "lindelta/sim/drive_bank.hpp"
#include "lindelta/sim/plant.hpp"
#include "lindelta/sim/plant_config.hpp"

namespace lindelta::sim {

class Rig {
 public:
  // The robot starts at rest with its platform at `start_pose` (or where
  // sim.start_position says); drive i has axes[i]'s node id, units and
  // encoder, its homing inputs on sim.rails[i]. Throws std::invalid_argument
  // if the plant's robot cannot stand there.
  Rig(const Robot& model, const PlantConfig& sim, const std::array<canopen::AxisConfig, kAxes>& axes,
      const Vec3& start_pose);

  can::Bus& master_bus() noexcept { return *master_; }
  can::InProcEndpoint& master_endpoint() noexcept { return *master_; }  // e.g. to deliver an error frame
  can::InProcBus& hub() noexcept { return hub_; }
  can::Nanos now() const noexcept { return hub_.now(); }
  SimDrive& drive(int i) noexcept { return (*bank_)[static_cast<std::size_t>(i)]; }
  Plant& plant() noexcept { return *plant_; }
  // The machine's true slider positions when the drives last sampled theirs
  // (the SYNC of the last advance()): what the TPDOs read in the next cycle describe.
  const Vec3& sampled_d() const noexcept { return sampled_; }

  // Puts the robot at rest at slider positions d (e.g. beyond a soft limit).
  void place(const Vec3& d) noexcept { plant_->reset(d, ptrs()); }

  // Every drive answers SDOs `sdo_delay` [s] late; with `real_time` the
  // bus's virtual clock is held to the wall clock while the master waits in
  // set-up, so the bring-up lasts as long as it would on a real bus.
  void slow_setup(double sdo_delay, bool real_time);

  // After the master's write(): the drives take their frames (RPDOs latched at
  // SYNC, TPDOs sent), the robot moves one period, virtual time advances.
  Status advance(double period) noexcept;

 private:
  std::array<SimDrive*, kAxes> ptrs() noexcept { return {&drive(0), &drive(1), &drive(2)}; }
  can::InProcBus hub_;
  can::InProcEndpoint* master_ = nullptr;
  std::unique_ptr<DriveBank> bank_;
  std::unique_ptr<Plant> plant_;
  Vec3 sampled_ = Vec3::Zero();
};

}  // namespace lindelta::sim
