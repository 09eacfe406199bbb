// Inverse dynamics by virtual work (MODEL.md §3). noexcept, allocation-free.
#pragma once
#include "lindelta/model/data.hpp"
#include "lindelta/model/robot.hpp"

namespace lindelta {

// Motor torques for the state already in `data` (after kinematics): the
// Cartesian route, generalized force Q, f = J⁻ᵀQ + m_s(d̈ − g·s), τ = r f + J_m d̈/r,
// plus friction and the external platform force f_ext. Writes data.tau.
Status inverse_dynamics(const Robot& robot, Data& data, const Vec3& f_ext = Vec3::Zero()) noexcept;

// Convenience: kinematics(P, ẋ, ẍ) then inverse_dynamics.
Status inverse_dynamics(const Robot& robot, Data& data, const Vec3& P, const Vec3& P_dot,
                        const Vec3& P_ddot, const Vec3& f_ext = Vec3::Zero()) noexcept;

// Joint-space terms at the configuration and velocity in `data` (after
// jacobian and velocity): τ = M(d) d̈ + c(d, ḋ) + G(d) (+ friction, external).
void mass_matrix(const Robot& robot, Data& data) noexcept;    // data.Jv, data.Jw, data.Lambda, data.M
void velocity_term(const Robot& robot, Data& data) noexcept;  // data.c (needs mass_matrix's Lambda)
void gravity_term(const Robot& robot, Data& data) noexcept;   // data.G
void joint_terms(const Robot& robot, Data& data) noexcept;    // all three

// Forward dynamics in slider coordinates: d̈ = M(d)⁻¹ (τ − c(d, ḋ) − G(d) − τ_f(ḋ))
// for motor torques τ (joint_state + joint_terms at (d, ḋ) through `data`).
Status forward_dynamics(const Robot& robot, Data& data, const Vec3& d, const Vec3& d_dot, const Vec3& tau,
                        Vec3& d_ddot) noexcept;

// Friction torque for joint velocities ḋ (zero when the drives have none).
Vec3 friction_torque(const Robot& robot, const Vec3& d_dot) noexcept;

// Energies of all bodies at the state in `data` (after velocity): for power checks.
double kinetic_energy(const Robot& robot, const Data& data) noexcept;
double potential_energy(const Robot& robot, const Data& data) noexcept;

}  // namespace lindelta
