// A rigid transform from a measuring device's frame to the robot's base
// frame: p_base = R p_device + t.
#pragma once
#include <vector>

#include "lindelta/model/types.hpp"

namespace lindelta::calibrate {

struct RigidFrame {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  Vec3 apply(const Vec3& p) const { return R * p + t; }
  Vec3 inverse(const Vec3& p) const { return R.transpose() * (p - t); }
};

// The rotation and shift that best carry points `from` onto `to` (least
// squares, Kabsch/Umeyama; a proper rotation). `mirrored` is set when a
// reflection would fit better than any rotation (a left-handed device frame).
RigidFrame fit_rigid(const std::vector<Vec3>& from, const std::vector<Vec3>& to, bool* mirrored = nullptr);

// Roll, pitch, yaw of R in URDF's convention R = Rz(y) Ry(p) Rx(r).
Vec3 rpy_of(const Mat3& R);

// SO(3): exp(ω) and its left Jacobian (exp(ω + δ) ≈ exp(J_l(ω) δ) exp(ω)).
Mat3 exp_so3(const Vec3& w);
Mat3 left_jacobian_so3(const Vec3& w);
Mat3 skew(const Vec3& v);

}  // namespace lindelta::calibrate
