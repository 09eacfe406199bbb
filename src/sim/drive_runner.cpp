#include "lindelta/sim/drive_runner.hpp"

#include <algorithm>

namespace lindelta::sim {

DriveRunner::DriveRunner(can::Bus& bus, std::vector<SimDrive*> drives) : bus_(bus), drives_(std::move(drives)) {}

void DriveRunner::power_on() noexcept {
  last_ = bus_.now();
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
  // A stalled host (or a qemu guest) must not hand the motor model one huge step.
  const double dt = std::clamp((now - last_).count() * 1e-9, 0.0, 0.02);
  last_ = now;
  for (SimDrive* d : drives_) {
    d->step_motor(dt);
    d->tick(now);
  }
}

void DriveRunner::run(const std::atomic<bool>& stop) noexcept {
  while (!stop.load(std::memory_order_relaxed)) step(std::chrono::milliseconds(1));
}

}  // namespace lindelta::sim
