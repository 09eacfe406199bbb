// sim.engine: lindelta — the plant integrates lindelta's own forward dynamics
// of the plant's robot (plant_robot()), M(d) d̈ = τ − c − G − τ_f, by RK4 with
// the drives' torque held over each substep; a braked slider is a locked joint.
#pragma once
#include "lindelta/model/data.hpp"
#include "lindelta/sim/plant.hpp"

namespace lindelta::sim {

class LindeltaPlant final : public Plant {
 public:
  LindeltaPlant(const Robot& model, const PlantConfig& sim, const std::array<canopen::AxisConfig, 3>& axes);

  Vec3 platform() const noexcept override { return data_.P; }
  std::string_view engine() const noexcept override { return "lindelta"; }

 private:
  Status place(const Vec3& d) noexcept override;
  Status advance(double h, const Vec3& tau, const Locks& locked, Vec3& d, Vec3& dd) noexcept override;
  void period_done() noexcept override;  // the platform pose, for observers
  Status derivative(const Vec3& d, const Vec3& dd, const Vec3& tau, const Locks& locked, Vec3& ddd) noexcept;

  Data data_;
  Vec3 last_d_ = Vec3::Zero(), last_dd_ = Vec3::Zero();
};

}  // namespace lindelta::sim
