// The simulated robot: the forward dynamics of a robot model, M d̈ = τ − c − G − τ_f,
// driven by three simulated drives' torques and integrated (RK4, torque held over
// each substep) at a finer step than the control cycle. It may be another
// machine than the controller's model (PlantConfig: a machine of its own, mass
// mismatch, friction, torque-sensor noise), so that "measured" is not simply
// "theoretical". A slider is locked while its drive's holding brake holds
// (SimDrive::brake_engaged()).
// Everything after construction is noexcept and allocation-free.
#pragma once
#include <array>
#include <span>
#include <random>
#include <vector>

#include "lindelta/canopen/master_config.hpp"
#include "lindelta/model/data.hpp"
#include "lindelta/model/robot.hpp"
#include "lindelta/sim/drive.hpp"
#include "lindelta/sim/plant_config.hpp"

namespace lindelta::sim {

// The plant's own robot: PlantConfig's machine if it names one, else the
// model, with PlantConfig's mismatch and friction applied.
Robot plant_robot(const Robot& model, const PlantConfig& sim);

// drive_params() for drives that move this robot: each CSP loop is tuned to the
// inertia it really sees, M_ii · r at slider positions d (θ = d / r), as a real
// drive's auto-tuning would.
std::vector<DriveParams> robot_drive_params(const std::array<canopen::AxisConfig, 3>& axes, const Robot& robot,
                                           const Vec3& d, std::span<const DriveProfile> profiles = {});

class RobotPlant {
 public:
  RobotPlant(const Robot& model, const PlantConfig& sim, const std::array<canopen::AxisConfig, 3>& axes);

  // At rest at slider positions d; the drives' encoders are set to match.
  void reset(const Vec3& d, std::array<SimDrive*, 3> drives) noexcept;
  // One control period: `substeps` × (feedback → drive torque → RK4 step).
  Status step(std::array<SimDrive*, 3> drives, double period) noexcept;

  const Vec3& d() const noexcept { return d_; }
  const Vec3& dd() const noexcept { return dd_; }
  const Vec3& platform() const noexcept { return data_.P; }
  const Vec3& torque() const noexcept { return tau_; }  // applied by the drives, model sign
  bool braked(int i) const noexcept { return braked_[i]; }
  const Robot& robot() const noexcept { return robot_; }

 private:
  Status derivative(const Vec3& d, const Vec3& dd, Vec3& ddd) noexcept;
  void feedback(std::array<SimDrive*, 3>& drives, const Vec3& torque) noexcept;

  Robot robot_;
  PlantConfig sim_;
  std::array<canopen::AxisConfig, 3> axes_;
  Data data_;
  Vec3 d_ = Vec3::Zero(), dd_ = Vec3::Zero(), tau_ = Vec3::Zero();
  Eigen::Array<bool, 3, 1> braked_ = Eigen::Array<bool, 3, 1>::Constant(true);
  std::mt19937 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace lindelta::sim
