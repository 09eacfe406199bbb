// Inverse dynamics by virtual work and the joint-space form (docs/model.md
// §4–6). noexcept, allocation-free.
#pragma once
#include "lindelta/model/data.hpp"
#include "lindelta/model/robot.hpp"

namespace lindelta {

// Motor torques for the state already in `data` (after kinematics): the
// generalized force on the platform Q, belt forces f = J⁻ᵀQ + (slider and rod
// ends on the rail), τ = r f + J_m d̈/r, plus friction and the external
// platform force f_ext. Writes data.tau, tau_friction, tau_external.
Status inverse_dynamics(const Robot& robot, Data& data, const Vec3& f_ext = Vec3::Zero()) noexcept;

// Convenience: kinematics(P, ẋ, ẍ) then inverse_dynamics.
Status inverse_dynamics(const Robot& robot, Data& data, const Vec3& P, const Vec3& P_dot,
                        const Vec3& P_ddot, const Vec3& f_ext = Vec3::Zero()) noexcept;

// Joint-space terms: τ = M(d) d̈ + c(d, ḋ) + G(d) (+ friction, external).
void mass_matrix(const Robot& robot, Data& data) noexcept;    // data.M_d, data.M (after jacobian)
void velocity_term(const Robot& robot, Data& data) noexcept;  // data.c (after velocity)
void gravity_term(const Robot& robot, Data& data) noexcept;   // data.G (after jacobian)
void joint_terms(const Robot& robot, Data& data) noexcept;    // all three (after velocity)

// The symmetric joint-space inertia in motor angles, R M_d R [kg·m²]
// (T = ½ θ̇ᵀ M_θ θ̇; its diagonal is what each drive's torque loop sees), after mass_matrix.
Mat3 motor_inertia(const Robot& robot, const Data& data) noexcept;

// Forward dynamics in slider coordinates: d̈ = M(d)⁻¹ (τ − c(d, ḋ) − G(d) − τ_f(ḋ))
// for motor torques τ (joint_state + joint_terms at (d, ḋ) through `data`),
// solved on the symmetric M_d by Cholesky.
Status forward_dynamics(const Robot& robot, Data& data, const Vec3& d, const Vec3& d_dot, const Vec3& tau,
                        Vec3& d_ddot) noexcept;

// Friction torque for joint velocities ḋ (zero when the drives have none).
Vec3 friction_torque(const Robot& robot, const Vec3& d_dot) noexcept;

// Energies of all bodies at the state in `data` (after velocity), computed
// from the bodies' own velocities (link ω and I, not M_d): for power checks.
double kinetic_energy(const Robot& robot, const Data& data) noexcept;
double potential_energy(const Robot& robot, const Data& data) noexcept;

}  // namespace lindelta
