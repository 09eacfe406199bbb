// sim.engine: pinocchio — a simulated machine that is not lindelta's model.
// Pinocchio builds the kinematic tree from the URDF file with its own parser
// (rails, universal joints, links, the platform; every body's mass, centre of
// mass and inertia tensor as the URDF gives them), closes the three loops with
// CONTACT_3D constraints between link_i_tip and platform_joint_i, and
// integrates its constrained forward dynamics (constraintDynamics: the KKT
// system with Baumgarte correction of the closures' drift) by RK4. The URDF's
// floating platform joint becomes a translation joint: the parallelograms keep
// the platform's orientation, which Pinocchio's point constraints cannot
// express. The motors act on the slider joints: rotor inertia J_m / r² as the
// joints' armature, friction τ_f(θ̇) / r and the drives' torque τ / r as joint
// forces (the machine's YAML gives r, J_m, friction, payload and gravity). A
// braked slider is welded to the world by one more constraint.
// Nothing of lindelta's model (kinematics, dynamics) is used here.
#pragma once
#include <array>
#include <memory>
#include <string>

#include "lindelta/sim/plant.hpp"

namespace lindelta::sim {

class PinocchioPlant final : public Plant {
 public:
  // `urdf`: the machine's URDF file. Throws std::invalid_argument naming the
  // file and what is missing or not as the URDF contract says.
  PinocchioPlant(const Robot& model, const PlantConfig& sim, const std::array<canopen::AxisConfig, 3>& axes,
                 const std::string& urdf);
  ~PinocchioPlant() override;

  Vec3 platform() const noexcept override;
  std::string_view engine() const noexcept override { return "pinocchio"; }
  ClosureDrift drift() const noexcept override;

  // For checks against another model: the sliders' accelerations under motor
  // torques tau (model sign) with the mechanism at slider positions d moving
  // at ḋ (the loops assembled and their velocities solved by this engine).
  // Leaves the plant's own state as it was.
  Status slider_accelerations(const Vec3& d, const Vec3& d_dot, const Vec3& tau, Vec3& d_ddot) noexcept;

 private:
  Status place(const Vec3& d) noexcept override;
  Status advance(double h, const Vec3& tau, const Locks& locked, Vec3& d, Vec3& dd) noexcept override;
  void period_done() noexcept override;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Makes sim.engine: pinocchio available to make_plant() in this program.
void use_pinocchio_engine() noexcept;

}  // namespace lindelta::sim
