#include "lindelta/sim/plant.hpp"

#include "lindelta/model/dynamics.hpp"
#include "lindelta/sim/drive_bank.hpp"
#include "lindelta/model/kinematics.hpp"

namespace lindelta::sim {

Robot plant_robot(const Robot& model, const PlantConfig& sim) {
  Robot r = sim.machine ? *sim.machine : model;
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

RobotPlant::RobotPlant(const Robot& model, const PlantConfig& sim, const std::array<canopen::AxisConfig, 3>& axes)
    : robot_(plant_robot(model, sim)), sim_(sim), axes_(axes), rng_(sim.seed) {
  validate(sim_);
}

void RobotPlant::feedback(std::array<SimDrive*, 3>& drives, const Vec3& torque) noexcept {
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

void RobotPlant::reset(const Vec3& d, std::array<SimDrive*, 3> drives) noexcept {
  d_ = d;
  dd_.setZero();
  tau_.setZero();
  joint_state(robot_, data_, d_, dd_);
  feedback(drives, tau_);
}

Status RobotPlant::derivative(const Vec3& d, const Vec3& dd, Vec3& ddd) noexcept {
  if (!braked_.any()) return forward_dynamics(robot_, data_, d, dd, tau_, ddd);
  ddd.setZero();
  if (braked_.all()) return Status::Ok;
  // A braked slider is a locked joint: d̈_B = 0, and the free ones obey
  // M_FF d̈_F = (τ − c − G − τ_f)_F (the brakes take the rest).
  const Status st = joint_state(robot_, data_, d, dd);
  if (st == Status::NonFinite || st == Status::Inconsistent || !data_.Jinv.allFinite()) return st;
  joint_terms(robot_, data_);
  const Vec3 rhs = tau_ - data_.c - data_.G - friction_torque(robot_, dd);
  int free_idx[3], n = 0;
  for (int i = 0; i < 3; ++i)
    if (!braked_[i]) free_idx[n++] = i;
  if (n == 1) {
    ddd[free_idx[0]] = rhs[free_idx[0]] / data_.M(free_idx[0], free_idx[0]);
  } else {
    Eigen::Matrix2d Mff;
    Eigen::Vector2d b;
    for (int a = 0; a < 2; ++a) {
      b[a] = rhs[free_idx[a]];
      for (int c = 0; c < 2; ++c) Mff(a, c) = data_.M(free_idx[a], free_idx[c]);
    }
    const Eigen::Vector2d x = Mff.partialPivLu().solve(b);
    ddd[free_idx[0]] = x[0];
    ddd[free_idx[1]] = x[1];
  }
  return ddd.allFinite() ? Status::Ok : Status::Singular;
}

Status RobotPlant::step(std::array<SimDrive*, 3> drives, double period) noexcept {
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
    // RK4 on (d, ḋ) with the drives' torque held over the substep.
    Vec3 a1, a2, a3, a4;
    Status st = derivative(d_, dd_, a1);
    if (st == Status::Ok) st = derivative(d_ + 0.5 * h * dd_, dd_ + 0.5 * h * a1, a2);
    if (st == Status::Ok) st = derivative(d_ + 0.5 * h * dd_ + 0.25 * h * h * a1, dd_ + 0.5 * h * a2, a3);
    if (st == Status::Ok) st = derivative(d_ + h * dd_ + 0.5 * h * h * a2, dd_ + h * a3, a4);
    if (st != Status::Ok) return st;
    d_ += h * dd_ + (h * h / 6.0) * (a1 + a2 + a3);
    dd_ += (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    mean += tau_ / sim_.substeps;
  }
  // A drive's torque actual is its current filtered over the sampling period.
  feedback(drives, mean);
  joint_state(robot_, data_, d_, dd_);  // platform pose for observers
  return Status::Ok;
}

}  // namespace lindelta::sim
