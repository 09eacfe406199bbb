// Runs simulated drives that share one bus (e.g. three on a SocketCAN vcan0)
// in real time: wait for a frame (1 ms at most), hand it to every drive, tick
// them and step their built-in motor models by the elapsed bus time, or, given
// a robot plant, step the simulated robot they drive. Used by the
// lindelta_simdrives program and the vcan integration tests.
#pragma once
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "lindelta/can/bus.hpp"
#include "lindelta/sim/drive.hpp"
#include "lindelta/sim/fault_script.hpp"
#include "lindelta/sim/plant.hpp"

namespace lindelta::sim {

class DriveRunner {
 public:
  // With a plant, there must be three drives (axes 1..3 in order).
  DriveRunner(can::Bus& bus, std::vector<SimDrive*> drives, Plant* plant = nullptr);
  void power_on() noexcept;
  // One pass: receive for up to `wait`, dispatch, tick, step the motors.
  void step(can::Nanos wait) noexcept;
  // step() until `stop` becomes true.
  void run(const std::atomic<bool>& stop) noexcept;
  // A fault script, applied by bus time since power_on(); `report` hears of
  // each fault as it is applied and undone (from the thread that steps).
  void set_faults(FaultSchedule* faults, std::function<void(const std::string&)> report = {});

 private:
  can::Bus& bus_;
  std::vector<SimDrive*> drives_;
  Plant* plant_ = nullptr;
  can::Nanos last_{0}, t0_{0};
  FaultSchedule* faults_ = nullptr;
  std::function<void(const std::string&)> report_;
};

}  // namespace lindelta::sim
