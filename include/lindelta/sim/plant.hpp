// The simulated robot: what three simulated drives move. One interface, two
// engines (the config's sim.engine):
//   lindelta   LindeltaPlant (sim/lindelta_plant.hpp): lindelta's own forward
//              dynamics, M d̈ = τ − c − G − τ_f, RK4.
//   pinocchio  PinocchioPlant (lindelta_sim_pinocchio, sim/pinocchio_plant.hpp):
//              Pinocchio's constrained dynamics of the URDF's kinematic tree with
//              its three loop closures; no lindelta model code.
// The drives' side is common and lives here: each substep the drives see the
// slider positions and speeds, apply their torque (held over the substep), and
// lock their slider while their holding brake holds (SimDrive::brake_engaged());
// a drive's torque actual is its mean over the period plus the torque sensor's
// noise. Everything after construction is noexcept and allocation-free.
#pragma once
#include <array>
#include <random>
#include <span>
#include <string_view>
#include <vector>

#include "lindelta/canopen/master_config.hpp"
#include "lindelta/model/robot.hpp"
#include "lindelta/sim/drive.hpp"
#include "lindelta/sim/plant_config.hpp"

namespace lindelta::sim {

// The plant's own robot: PlantConfig's machine if it names one, else the
// model, with PlantConfig's mismatch and friction applied, and its travel
// reaching the rails' hard stops (sim.rails).
Robot plant_robot(const Robot& model, const PlantConfig& sim);

// drive_params() for drives that move this robot: each CSP loop is tuned to the
// inertia it really sees, M_ii · r at slider positions d (θ = d / r), as a real
// drive's auto-tuning would.
std::vector<DriveParams> robot_drive_params(const std::array<canopen::AxisConfig, 3>& axes, const Robot& robot,
                                           const Vec3& d, std::span<const DriveProfile> profiles = {});

// How well the engine keeps the mechanism closed: |rod tip − platform joint|
// over the three loop closures, since the last reset (zero for an engine that
// solves the loops in closed form).
struct ClosureDrift {
  double max_position = 0;  // [m]
  double rms_position = 0;  // [m] over every period's end
  double max_velocity = 0;  // [m/s]
  long samples = 0;
};

class Plant {
 public:
  virtual ~Plant() = default;
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  // At rest at slider positions d; the drives' encoders are set to match.
  void reset(const Vec3& d, std::array<SimDrive*, 3> drives) noexcept;
  // One control period: `substeps` × (feedback → drive torque → engine step).
  Status step(std::array<SimDrive*, 3> drives, double period) noexcept;

  const Vec3& d() const noexcept { return d_; }
  const Vec3& dd() const noexcept { return dd_; }
  const Vec3& torque() const noexcept { return tau_; }  // applied by the drives, model sign
  bool braked(int i) const noexcept { return braked_[i]; }
  const Robot& robot() const noexcept { return robot_; }  // the machine's drives, payload, gravity

  virtual Vec3 platform() const noexcept = 0;
  virtual std::string_view engine() const noexcept = 0;
  virtual ClosureDrift drift() const noexcept { return {}; }

 protected:
  Plant(const Robot& machine, const PlantConfig& sim, const std::array<canopen::AxisConfig, 3>& axes);
  using Locks = std::array<bool, 3>;
  // The engine: at rest at d (a consistent pose of the whole mechanism).
  virtual Status place(const Vec3& d) noexcept = 0;
  // The engine: advance by h with motor torques tau (model sign) held, the
  // sliders in `locked` held still; writes the new slider positions and speeds.
  virtual Status advance(double h, const Vec3& tau, const Locks& locked, Vec3& d, Vec3& dd) noexcept = 0;
  // The engine: after each period (e.g. to measure its loop-closure residual).
  virtual void period_done() noexcept {}

  Robot robot_;
  PlantConfig sim_;

 private:
  void feedback(std::array<SimDrive*, 3>& drives, const Vec3& torque) noexcept;
  Vec3 stop_torque() const noexcept;  // the rails' hard stops (sim.rails), in motor torque

  std::array<canopen::AxisConfig, 3> axes_;
  Vec3 d_ = Vec3::Zero(), dd_ = Vec3::Zero(), tau_ = Vec3::Zero();
  Locks braked_ = {true, true, true};
  std::array<std::array<double, 2>, 3> stops_{};  // [m] each rail's hard stops
  Status placed_ = Status::Ok;
  std::mt19937 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace lindelta::sim
