// `--bus sim`: three simulated CiA 402 drives on an in-process bus, coupled to
// the simulated robot (the model's forward dynamics). The master talks to it
// through master_bus() exactly as it would to real drives on SocketCAN.
#pragma once
#include <array>
#include <memory>

#include "lindelta/can/inproc_bus.hpp"
#include "lindelta/controller_config.hpp"
#include "lindelta/robot.hpp"
#include "lindelta/sim/drive.hpp"
#include "lindelta/sim/plant.hpp"

namespace lindelta::run {

// The simulated drive of axis i for this robot and config (node, encoder,
// torque rating, and the reflected inertia its CSP loop is tuned for).
sim::DriveParams sim_drive_params(const Robot& robot, const ControllerConfig& cfg, int axis, const Vec3& d);

class SimRig {
 public:
  // The robot starts at rest with its platform at `start_pose`.
  SimRig(const Robot& model, const ControllerConfig& cfg, const Vec3& start_pose);

  can::Bus& master_bus() noexcept { return *master_; }
  can::InProcBus& hub() noexcept { return hub_; }
  sim::SimDrive& drive(int i) noexcept { return *drives_[i]; }
  sim::RobotPlant& plant() noexcept { return *plant_; }

  // Puts the robot at rest at slider positions d (e.g. beyond a soft limit).
  void place(const Vec3& d) noexcept { plant_->reset(d, ptrs()); }

  // After the master's write(): the drives take their frames (RPDOs latched at
  // SYNC, TPDOs sent), the robot moves one period, virtual time advances.
  Status advance(double period) noexcept;

 private:
  std::array<sim::SimDrive*, 3> ptrs() noexcept { return {drives_[0].get(), drives_[1].get(), drives_[2].get()}; }
  can::InProcBus hub_;
  can::InProcEndpoint* master_ = nullptr;
  std::array<std::unique_ptr<sim::SimDrive>, 3> drives_;
  std::unique_ptr<sim::RobotPlant> plant_;
};

}  // namespace lindelta::run
