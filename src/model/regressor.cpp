#include "lindelta/model/regressor.hpp"

#include <array>
#include <cmath>

#include "lindelta/model/kinematics.hpp"
#include "stage.hpp"

namespace lindelta {

using P = DynParamIndex;

std::string_view dyn_param_name(int j) noexcept {
  static constexpr std::array<std::string_view, kNumDynParams> names{
      "m_P",  "m_s1", "m_s2", "m_s3", "m_l1", "m_l2", "m_l3", "J_m1",
      "J_m2", "J_m3", "F_c1", "F_c2", "F_c3", "F_v1", "F_v2", "F_v3"};
  return j >= 0 && j < kNumDynParams ? names[static_cast<std::size_t>(j)] : "?";
}

std::string_view dyn_param_unit(int j) noexcept {
  if (j < 0 || j >= kNumDynParams) return "?";
  if (j < P::rotor) return "kg";
  if (j < P::coulomb) return "kg·m²";
  if (j < P::viscous) return "N·m";
  return "N·m·s/rad";
}

DynParams dyn_params(const Robot& robot) noexcept {
  DynParams th;
  th[P::platform] = robot.m_p + robot.m_load;
  for (int i = 0; i < 3; ++i) {
    th[P::slider + i] = robot.chain[i].m_s;
    th[P::link + i] = robot.chain[i].m_l;
    th[P::rotor + i] = robot.drive[i].J_m;
    th[P::coulomb + i] = robot.drive[i].F_c;
    th[P::viscous + i] = robot.drive[i].F_v;
  }
  return th;
}

void set_dyn_params(Robot& robot, const DynParams& th) noexcept {
  robot.m_p = th[P::platform] - robot.m_load;
  for (int i = 0; i < 3; ++i) {
    robot.chain[i].m_s = th[P::slider + i];
    robot.chain[i].m_l = th[P::link + i];
    robot.drive[i].J_m = th[P::rotor + i];
    robot.drive[i].F_c = th[P::coulomb + i];
    robot.drive[i].F_v = th[P::viscous + i];
  }
}

void regressor(const Robot& robot, const Data& data, Regressor& Y) noexcept {
  stage::require(data, Stage::Acceleration, "regressor");
  // Each column is inverse_dynamics in the paper's form (docs/model.md §4.2) with one parameter 1 and
  // the others 0. A platform-space generalized force Q reaches the motors as
  // τ = R J⁻ᵀ Q (R = diag r_i).
  const Vec3& g = robot.g;
  const auto to_motors = [&](const Vec3& Q, int col) {
    const Vec3 f = data.Jinv.transpose() * Q;
    for (int k = 0; k < 3; ++k) Y(k, col) = robot.drive[k].r * f[k];
  };
  Y.setZero();
  to_motors(data.P_ddot - g, P::platform);  // Q = ẍ − g
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    const Drive& dr = robot.drive[i];
    // Link of unit mass: Q = J_viᵀ(a_ci − g) + J_ωiᵀ(I_i ω̇_i + ω_i × I_i ω_i),
    // I_i = (l_i²/12)(E3 − e_i e_iᵀ), the link Jacobians applied as in inverse_dynamics.
    const Vec3& e = data.e[i];
    const double k = ch.l * ch.l / 12.0;
    const auto I = [&](const Vec3& v) -> Vec3 { return k * (v - e * e.dot(v)); };
    const Vec3 x = 0.5 * (data.P_ddot + data.d_ddot[i] * ch.s) - g;                // a_ci − g
    const Vec3 z = (I(data.wd[i]) + data.w[i].cross(I(data.w[i]))).cross(e) / ch.l;
    const Vec3 Q = 0.5 * x + z + data.J.row(i).transpose() * ch.s.dot(0.5 * x - z);
    to_motors(Q, P::link + i);
    // The slider, the rotor and friction act on their own axis only.
    const double theta_dot = data.d_dot[i] / dr.r;
    Y(i, P::slider + i) = dr.r * (data.d_ddot[i] - g.dot(ch.s));
    Y(i, P::rotor + i) = data.d_ddot[i] / dr.r;
    Y(i, P::coulomb + i) = std::tanh(theta_dot / dr.w_c);
    Y(i, P::viscous + i) = theta_dot;
  }
}

Status joint_acceleration(const Robot& robot, Data& data, const Vec3& d_ddot) noexcept {
  if (!d_ddot.allFinite()) {
    data.chain = -1;
    return Status::NonFinite;
  }
  const Status st = acceleration(robot, data, data.Jinv * (d_ddot - data.u));
  data.d_ddot = d_ddot;  // exact, not re-multiplied
  return st;
}

Status joint_regressor(const Robot& robot, Data& data, const Vec3& d, const Vec3& d_dot, const Vec3& d_ddot,
                       Regressor& Y) noexcept {
  Y.setZero();
  const Status st = joint_state(robot, data, d, d_dot);
  if (st == Status::NonFinite || st == Status::Inconsistent || !data.Jinv.allFinite()) return st;
  const int chain = data.chain;
  const Status acc = joint_acceleration(robot, data, d_ddot);
  if (acc != Status::Ok) return acc;
  regressor(robot, data, Y);
  data.chain = chain;
  return st;
}

}  // namespace lindelta
