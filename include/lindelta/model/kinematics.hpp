// Closed-form kinematics (docs/model.md §3). All functions are noexcept, allocate
// nothing and write only into `data`; each step builds on the previous ones.
#pragma once
#include "lindelta/model/data.hpp"
#include "lindelta/model/robot.hpp"

namespace lindelta {

// P → d, e_i, e_i·s_i. Unreachable if Δ_i < 0; OutOfTravel if d_i leaves the rail
// (d, e are still filled so the caller can report by how much).
Status inverse_kinematics(const Robot& robot, Data& data, const Vec3& P) noexcept;

// d → P by trilateration (the mode below the plane of the sphere centres),
// then e_i, e_i·s_i as IK would. Inconsistent if the spheres do not meet or
// the solution is not in the upper assembly mode.
Status forward_kinematics(const Robot& robot, Data& data, const Vec3& d) noexcept;

// J_x, J = J_d⁻¹ J_x, J⁻¹ and the margins; Singular below the robot's limits
// (J and J⁻¹ are still filled unless det J_x is exactly zero).
Status jacobian(const Robot& robot, Data& data) noexcept;

// ẋ → ḋ = J ẋ, ω_i, u_i (needs jacobian).
Status velocity(const Robot& robot, Data& data, const Vec3& P_dot) noexcept;

// ẍ → d̈ = J ẍ + u, ω̇_i (needs velocity).
Status acceleration(const Robot& robot, Data& data, const Vec3& P_ddot) noexcept;

// IK + jacobian + velocity + acceleration.
Status kinematics(const Robot& robot, Data& data, const Vec3& P, const Vec3& P_dot,
                  const Vec3& P_ddot) noexcept;

// Joint-space state (d, ḋ), e.g. measured: FK + jacobian + ẋ = J⁻¹ ḋ + velocity.
// OutOfTravel and Singular are reported with the state still filled (if J⁻¹
// exists); NonFinite and Inconsistent leave it unusable.
Status joint_state(const Robot& robot, Data& data, const Vec3& d, const Vec3& d_dot) noexcept;


}  // namespace lindelta
