#include "lindelta/sim/drive_bank.hpp"

#include <string>

namespace lindelta::sim {

std::vector<DriveParams> drive_params(std::span<const canopen::AxisConfig> axes, const Robot& robot,
                                      std::span<const DriveProfile> profiles) {
  std::vector<DriveParams> out;
  for (std::size_t i = 0; i < axes.size() && i < robot.drive.size(); ++i) {
    const canopen::AxisConfig& ax = axes[i];
    const Drive& dr = robot.drive[i];
    DriveParams p;
    p.node = static_cast<std::uint8_t>(ax.node_id);
    if (ax.counts_per_rev > 0) p.counts_per_rev = ax.counts_per_rev;
    if (ax.rated_torque > 0) p.rated_torque = ax.rated_torque;
    p.max_torque = ax.max_torque > 0 ? ax.max_torque : 3 * p.rated_torque;
    if (dr.J_m > 0) p.inertia = dr.J_m;
    p.coulomb = dr.F_c;
    p.viscous = dr.F_v;
    if (i < profiles.size()) p.profile = profiles[i];
    out.push_back(p);
  }
  return out;
}

DriveBank::DriveBank(can::InProcBus& hub, const std::vector<DriveParams>& params) : hub_(hub) {
  for (const DriveParams& p : params)
    drives_.push_back(std::make_unique<SimDrive>(hub.endpoint("drive" + std::to_string(p.node)), p));
  hub_.set_idle([this] { process(hub_.now()); });
}

DriveBank::~DriveBank() { hub_.set_idle({}); }

void DriveBank::power_on() noexcept {
  for (auto& d : drives_) d->power_on(hub_.now());
}

void DriveBank::process(can::Nanos now) noexcept {
  for (auto& d : drives_) d->process(now);
}

void DriveBank::step_motors(double dt) noexcept {
  for (auto& d : drives_) d->step_motor(dt);
}

}  // namespace lindelta::sim
