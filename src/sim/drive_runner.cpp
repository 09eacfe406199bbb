#include "lindelta/sim/drive_runner.hpp"

#include <algorithm>
#include <stdexcept>

namespace lindelta::sim {

DriveRunner::DriveRunner(can::Bus& bus, std::vector<SimDrive*> drives, Plant* plant)
    : bus_(bus), drives_(std::move(drives)), plant_(plant) {
  if (plant_ && drives_.size() != 3) throw std::invalid_argument("DriveRunner: a robot plant needs exactly three drives");
}

void DriveRunner::set_faults(FaultSchedule* faults, std::function<void(const std::string&)> report) {
  faults_ = faults;
  report_ = std::move(report);
}

void DriveRunner::power_on() noexcept {
  last_ = t0_ = bus_.now();
  for (SimDrive* d : drives_) d->power_on(last_);
}

void DriveRunner::step(can::Nanos wait) noexcept {
  can::Frame f;
  if (bus_.receive(f, wait) == can::RecvStatus::Ok) {
    const can::Nanos t = bus_.now();
    for (SimDrive* d : drives_) d->handle(f, t);
    for (int i = 0; i < 256 && bus_.poll(f) == can::RecvStatus::Ok; ++i)
      for (SimDrive* d : drives_) d->handle(f, t);
  }
  const can::Nanos now = bus_.now();
  if (faults_) {
    try {
      faults_->tick((now - t0_).count() * 1e-9, now, report_);
    } catch (...) {  // a report that cannot be printed must not stop the drives
    }
  }
  // A stalled host (or a qemu guest) must not hand the motor model one huge step.
  const double dt = std::clamp((now - last_).count() * 1e-9, 0.0, 0.02);
  last_ = now;
  if (plant_) {
    if (dt > 0) plant_->step({drives_[0], drives_[1], drives_[2]}, dt);
    for (SimDrive* d : drives_) d->tick(now);
    return;
  }
  for (SimDrive* d : drives_) {
    d->step_motor(dt);
    d->tick(now);
  }
}

void DriveRunner::run(const std::atomic<bool>& stop) noexcept {
  while (!stop.load(std::memory_order_relaxed)) step(std::chrono::milliseconds(1));
}

}  // namespace lindelta::sim
