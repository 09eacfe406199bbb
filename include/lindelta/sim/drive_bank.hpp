// A bank of simulated drives on the in-process bus, each on its own endpoint,
// for the simulated robot and tests: it installs the bus's idle hook so the
// drives answer while the master blocks in set-up, and processes them all once
// per cycle. drive_params() derives each drive from the controller's
// configuration (node id, encoder, rated and max torque, motor inertia and
// friction), as lindelta_simdrives does on a real interface.
#pragma once
#include <memory>
#include <vector>

#include "lindelta/can/inproc_bus.hpp"
#include <span>

#include "lindelta/canopen/master_config.hpp"
#include "lindelta/model/robot.hpp"
#include "lindelta/sim/drive.hpp"

namespace lindelta::sim {

// Axis i of `axes` is the drive of robot.drive[i], behaving as profiles[i]
// (lenient where none is given).
std::vector<DriveParams> drive_params(std::span<const canopen::AxisConfig> axes, const Robot& robot,
                                      std::span<const DriveProfile> profiles = {});

class DriveBank {
 public:
  // Set-up: one endpoint and drive per entry; replaces the hub's idle hook.
  DriveBank(can::InProcBus& hub, const std::vector<DriveParams>& params);
  ~DriveBank();
  DriveBank(const DriveBank&) = delete;
  DriveBank& operator=(const DriveBank&) = delete;

  std::size_t size() const noexcept { return drives_.size(); }
  SimDrive& operator[](std::size_t i) noexcept { return *drives_[i]; }

  void power_on() noexcept;
  // Each drive drains its endpoint (RPDOs, SYNC -> TPDO, SDO, NMT) and ticks.
  void process(can::Nanos now) noexcept;
  // The drives' built-in motor models, for use without a robot plant.
  void step_motors(double dt) noexcept;

 private:
  can::InProcBus& hub_;
  std::vector<std::unique_ptr<SimDrive>> drives_;
};

}  // namespace lindelta::sim
