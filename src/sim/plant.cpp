#include "lindelta/sim/plant.hpp"

#include "lindelta/model/data.hpp"
#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/sim/drive_bank.hpp"
#include "lindelta/sim/rail.hpp"

namespace lindelta::sim {

Robot plant_robot(const Robot& model, const PlantConfig& sim) {
  Robot r = sim.machine ? *sim.machine : model;
  // The machine's rails run on to their hard stops: its travel is theirs (and
  // a little: a slider pressed into a stop goes slightly beyond it).
  const std::array<canopen::AxisConfig, 3> none{};
  const std::array<Rail, 3> rails = resolve_rails(r, sim, none);
  for (std::size_t i = 0; i < 3; ++i) {
    r.chain[i].d_min = std::min(r.chain[i].d_min, rails[i].hard_low - 0.01);
    r.chain[i].d_max = std::max(r.chain[i].d_max, rails[i].hard_high + 0.01);
  }
  const double k = 1.0 + sim.mass_mismatch;
  r.m_p *= k;
  r.m_load *= k;
  for (auto& ch : r.chain) {
    ch.m_s *= k;
    ch.m_l *= k;
  }
  for (auto& dr : r.drive) {
    dr.J_m *= k;
    if (sim.friction) {
      dr.F_c = sim.friction_coulomb;
      dr.F_v = sim.friction_viscous;
    }
  }
  return r;
}

std::vector<DriveParams> robot_drive_params(const std::array<canopen::AxisConfig, 3>& axes, const Robot& robot,
                                           const Vec3& d, std::span<const DriveProfile> profiles) {
  std::vector<DriveParams> params = drive_params(axes, robot, profiles);
  Data data;
  joint_state(robot, data, d, Vec3::Zero());
  mass_matrix(robot, data);
  for (int i = 0; i < 3; ++i) params[i].inertia = data.M(i, i) * robot.drive[i].r;
  return params;
}

Plant::Plant(const Robot& machine, const PlantConfig& sim, const std::array<canopen::AxisConfig, 3>& axes)
    : robot_(machine), sim_(sim), axes_(axes), rng_(sim.seed) {
  validate(sim_);
  const std::array<Rail, 3> rails = resolve_rails(sim.machine ? *sim.machine : machine, sim, axes);
  for (std::size_t i = 0; i < 3; ++i) stops_[i] = {rails[i].hard_low, rails[i].hard_high};
}

// A slider pressed into a hard stop: a stiff, damped end of the rail that
// only pushes (the drive's own torque is what it measures).
Vec3 Plant::stop_torque() const noexcept {
  constexpr double k = 2e5, c = 2e3;  // [N/m], [N·s/m]
  Vec3 t = Vec3::Zero();
  for (int i = 0; i < 3; ++i) {
    const double r = robot_.drive[i].r;
    const auto& [lo, hi] = stops_[static_cast<std::size_t>(i)];
    if (d_[i] < lo) t[i] = r * std::max(0.0, k * (lo - d_[i]) - c * dd_[i]);
    else if (d_[i] > hi) t[i] = -r * std::max(0.0, k * (d_[i] - hi) + c * dd_[i]);
  }
  return t;
}

void Plant::feedback(std::array<SimDrive*, 3>& drives, const Vec3& torque) noexcept {
  for (int i = 0; i < 3; ++i) {
    const canopen::AxisConfig& ax = axes_[i];
    const double r = robot_.drive[i].r;
    // Motor side: θ = polarity·(d − home)/r, with the machine's own encoder
    // zero; torque in the motor's own sign.
    const double home = sim_.machine_home_offset ? (*sim_.machine_home_offset)[static_cast<std::size_t>(i)] : ax.home_offset;
    const double measured = ax.polarity * torque[i] + (sim_.torque_noise > 0 ? sim_.torque_noise * noise_(rng_) : 0.0);
    drives[i]->set_feedback(ax.polarity * (d_[i] - home) / r, ax.polarity * dd_[i] / r, measured);
  }
}

void Plant::reset(const Vec3& d, std::array<SimDrive*, 3> drives) noexcept {
  placed_ = place(d);
  d_ = d;
  dd_.setZero();
  tau_.setZero();
  feedback(drives, tau_);
}

Status Plant::step(std::array<SimDrive*, 3> drives, double period) noexcept {
  if (placed_ != Status::Ok) return placed_;
  const double h = period / sim_.substeps;
  Vec3 mean = Vec3::Zero();
  for (int k = 0; k < sim_.substeps; ++k) {
    feedback(drives, tau_);
    for (int i = 0; i < 3; ++i) {
      tau_[i] = axes_[i].polarity * drives[i]->torque(h);
      // The drive's holding brake locks its slider.
      braked_[i] = drives[i]->brake_engaged();
      if (braked_[i]) dd_[i] = 0.0;
    }
    const Status st = advance(h, tau_ + stop_torque(), braked_, d_, dd_);
    if (st != Status::Ok) return st;
    mean += tau_ / sim_.substeps;
  }
  // A drive's torque actual is its current filtered over the sampling period.
  feedback(drives, mean);
  period_done();
  return Status::Ok;
}

}  // namespace lindelta::sim
