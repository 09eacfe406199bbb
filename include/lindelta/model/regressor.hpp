// The torque is linear in the dynamic parameters: τ = Y(d, ḋ, d̈) θ.
// θ holds, in this order (SI units):
//   0        m_P    platform mass with the payload (m_p + m_load)
//   1..3     m_si   slider masses
//   4..6     m_li   link masses, each with its slender-rod inertia (m_li l_i²/12)(E3 − e eᵀ)
//   7..9     J_mi   rotor + coupling + pulley inertias
//   10..12   F_ci   Coulomb friction (the smoothed sign tanh(θ̇/w_c), w_c kept from the robot)
//   13..15   F_vi   viscous friction
// Geometry, pulley radii, w_c and g are not parameters: Y depends on them.
// noexcept and allocation-free, like the rest of the model.
#pragma once
#include <Eigen/Core>
#include <string_view>

#include "lindelta/model/data.hpp"
#include "lindelta/model/robot.hpp"

namespace lindelta {

inline constexpr int kNumDynParams = 16;
using DynParams = Eigen::Matrix<double, kNumDynParams, 1>;
using Regressor = Eigen::Matrix<double, 3, kNumDynParams>;

// Where each group starts in θ; chain/axis i adds i (0..2).
struct DynParamIndex {
  static constexpr int platform = 0, slider = 1, link = 4, rotor = 7, coulomb = 10, viscous = 13;
};

// "m_P", "m_s1", …, "F_v3"; "?" outside 0..15.
std::string_view dyn_param_name(int j) noexcept;
// "kg", "kg·m²", "N·m", "N·m·s/rad".
std::string_view dyn_param_unit(int j) noexcept;

// θ of a robot.
DynParams dyn_params(const Robot& robot) noexcept;
// Writes θ into a robot; the payload stays, so m_p = θ_0 − m_load.
void set_dyn_params(Robot& robot, const DynParams& theta) noexcept;

// Y at the state in `data` (after kinematics, or joint_state + joint_acceleration):
// τ = Y θ equals inverse_dynamics' data.tau (with no external force).
void regressor(const Robot& robot, const Data& data, Regressor& Y) noexcept;

// ẍ = J⁻¹(d̈ − u) and ω̇ for joint accelerations d̈ (after joint_state).
Status joint_acceleration(const Robot& robot, Data& data, const Vec3& d_ddot) noexcept;

// A measured joint state (d, ḋ, d̈): joint_state + joint_acceleration + regressor.
// Out-of-travel or small-margin states are still evaluated (the status says so);
// NonFinite, Inconsistent or a non-invertible J leave Y zero.
Status joint_regressor(const Robot& robot, Data& data, const Vec3& d, const Vec3& d_dot, const Vec3& d_ddot,
                       Regressor& Y) noexcept;

}  // namespace lindelta
