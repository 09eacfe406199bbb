// Runs simulated drives that share one bus (e.g. three on a SocketCAN vcan0)
// in real time: wait for a frame (1 ms at most), hand it to every drive, tick
// them and step their built-in motor models by the elapsed bus time. Used by
// the lindelta_simdrives program and the vcan integration tests.
#pragma once
#include <atomic>
#include <vector>

#include "lindelta/can/bus.hpp"
#include "lindelta/sim/drive.hpp"

namespace lindelta::sim {

class DriveRunner {
 public:
  DriveRunner(can::Bus& bus, std::vector<SimDrive*> drives);
  void power_on() noexcept;
  // One pass: receive for up to `wait`, dispatch, tick, step the motors.
  void step(can::Nanos wait) noexcept;
  // step() until `stop` becomes true.
  void run(const std::atomic<bool>& stop) noexcept;

 private:
  can::Bus& bus_;
  std::vector<SimDrive*> drives_;
  can::Nanos last_{0};
};

}  // namespace lindelta::sim
