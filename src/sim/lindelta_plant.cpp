#include "lindelta/sim/lindelta_plant.hpp"

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"

namespace lindelta::sim {

LindeltaPlant::LindeltaPlant(const Robot& model, const PlantConfig& sim,
                             const std::array<canopen::AxisConfig, 3>& axes)
    : Plant(plant_robot(model, sim), sim, axes) {}

Status LindeltaPlant::place(const Vec3& d) noexcept {
  last_d_ = d;
  last_dd_.setZero();
  joint_state(robot_, data_, d, Vec3::Zero());  // a pose outside the workspace fails in step()
  return Status::Ok;
}

void LindeltaPlant::period_done() noexcept { joint_state(robot_, data_, last_d_, last_dd_); }

Status LindeltaPlant::derivative(const Vec3& d, const Vec3& dd, const Vec3& tau, const Locks& locked,
                                 Vec3& ddd) noexcept {
  const bool any = locked[0] || locked[1] || locked[2];
  if (!any) return forward_dynamics(robot_, data_, d, dd, tau, ddd);
  ddd.setZero();
  if (locked[0] && locked[1] && locked[2]) return Status::Ok;
  // A braked slider is a locked joint: d̈_B = 0, and the free ones obey
  // M_FF d̈_F = (τ − c − G − τ_f)_F (the brakes take the rest).
  const Status st = joint_state(robot_, data_, d, dd);
  if (st == Status::NonFinite || st == Status::Inconsistent || !data_.Jinv.allFinite()) return st;
  joint_terms(robot_, data_);
  const Vec3 rhs = tau - data_.c - data_.G - friction_torque(robot_, dd);
  int free_idx[3], n = 0;
  for (int i = 0; i < 3; ++i)
    if (!locked[i]) free_idx[n++] = i;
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

Status LindeltaPlant::advance(double h, const Vec3& tau, const Locks& locked, Vec3& d, Vec3& dd) noexcept {
  // RK4 on (d, ḋ) with the drives' torque held over the substep.
  Vec3 a1, a2, a3, a4;
  Status st = derivative(d, dd, tau, locked, a1);
  if (st == Status::Ok) st = derivative(d + 0.5 * h * dd, dd + 0.5 * h * a1, tau, locked, a2);
  if (st == Status::Ok) st = derivative(d + 0.5 * h * dd + 0.25 * h * h * a1, dd + 0.5 * h * a2, tau, locked, a3);
  if (st == Status::Ok) st = derivative(d + h * dd + 0.5 * h * h * a2, dd + h * a3, tau, locked, a4);
  if (st != Status::Ok) return st;
  d += h * dd + (h * h / 6.0) * (a1 + a2 + a3);
  dd += (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  last_d_ = d;
  last_dd_ = dd;
  return Status::Ok;
}

}  // namespace lindelta::sim
