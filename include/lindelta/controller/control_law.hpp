// The control law as an interface: what the drives are sent each cycle, from
// the reference and the measured state. CSP with model torque feedforward and
// CST computed torque are two implementations; a user's own law is a third
// (derive from ControlLaw, pass it to the Controller).
//
// compute() runs in the cycle: noexcept, allocation-free, lock-free.
#pragma once
#include "lindelta/canopen/drive_mode.hpp"
#include "lindelta/control/gains.hpp"
#include "lindelta/model/data.hpp"
#include "lindelta/model/robot.hpp"
#include "lindelta/trajectory/torque_sample.hpp"

namespace lindelta::controller {

using canopen::DriveMode;

// What a law sees: the reference evaluated at the instant the command is for
// (lead() periods after this cycle: IK, ḋ, d̈ and τ = M d̈ + c + G of the
// reference), and the measured slider state predicted to that instant.
struct LawInput {
  const TorqueSample& ref;
  const Vec3& d;          // measured slider positions [m]
  const Vec3& d_dot;      // estimated slider velocities [m/s]
  const Vec3& tau_max;    // per motor [N·m]: the controller clamps to it anyway
  double period;          // [s]
};

// What a law commands. CSP: the target slider positions and the torque
// offset (0x60B2); CST: the target torque (0x6071); both in SI.
struct LawOutput {
  Vec3 position = Vec3::Zero();  // [m] (CSP)
  Vec3 torque = Vec3::Zero();    // [N·m]
};

class ControlLaw {
 public:
  virtual ~ControlLaw() = default;
  // The drives' mode this law commands (set at bring-up; it never changes).
  virtual DriveMode mode() const noexcept = 0;
  // How far ahead the command is for, in periods: a CSP drive interpolates to
  // its target over the coming period (1), a torque acts at once (0).
  virtual double lead() const noexcept = 0;
  // The share of every torque limit a plan must leave free for this law's
  // feedback on top of the planned torque (MovePlanOptions::margin).
  virtual double torque_headroom() const noexcept { return 0.0; }
  // Anything but Ok stops the motion (cause: control law).
  virtual Status compute(const Robot& robot, Data& data, const LawInput& in, LawOutput& out) noexcept = 0;
};

// CSP: the drive's own position loop follows d_ref; the model adds the torque
// it takes, τ(d_ref, ḋ_ref, d̈_ref), as feedforward.
class CspFeedforward final : public ControlLaw {
 public:
  DriveMode mode() const noexcept override { return DriveMode::Csp; }
  double lead() const noexcept override { return 1.0; }
  Status compute(const Robot& robot, Data& data, const LawInput& in, LawOutput& out) noexcept override;
};

// CST computed torque: τ = M(d)(d̈_ref + K_d ė + K_p e) + c(d, ḋ) + G(d) + τ_f(ḋ).
class CstComputedTorque final : public ControlLaw {
 public:
  explicit CstComputedTorque(const ControlGains& gains) noexcept : gains_(gains) {}
  DriveMode mode() const noexcept override { return DriveMode::Cst; }
  double lead() const noexcept override { return 0.0; }
  // Computed torque adds K_p e + K_d ė to the planned torque (docs/motion.md).
  double torque_headroom() const noexcept override { return 0.05; }
  Status compute(const Robot& robot, Data& data, const LawInput& in, LawOutput& out) noexcept override;
  const ControlGains& gains() const noexcept { return gains_; }

 private:
  ControlGains gains_;
};

}  // namespace lindelta::controller
