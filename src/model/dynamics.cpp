#include "lindelta/model/dynamics.hpp"

#include <cmath>

#include "lindelta/model/kinematics.hpp"

namespace lindelta {
namespace {

// Slender-rod inertia about the link's centre of mass, base frame:
// I_i = (m_l l_i²/12)(E3 − e_i e_iᵀ), applied without forming the matrix.
struct RodInertia {
  double k;  // m_l l²/12
  const Vec3& e;
  RodInertia(const Chain& ch, const Vec3& e_i) noexcept : k(ch.m_l * ch.l * ch.l / 12.0), e(e_i) {}
  Vec3 operator*(const Vec3& x) const noexcept { return k * (x - e * e.dot(x)); }
  Mat3 operator*(const Mat3& X) const noexcept { return k * (X - e * (e.transpose() * X)); }
};

double platform_mass(const Robot& robot) noexcept { return robot.m_p + robot.m_load; }

Mat3 skew(const Vec3& v) noexcept {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

}  // namespace

Vec3 friction_torque(const Robot& robot, const Vec3& d_dot) noexcept {
  Vec3 tau;
  for (int i = 0; i < 3; ++i) {
    const Drive& dr = robot.drive[i];
    const double theta_dot = d_dot[i] / dr.r;
    // τ_f = F_c sign(θ̇) + F_v θ̇, sign smoothed over |θ̇| ≲ w_c.
    tau[i] = (dr.F_c != 0.0 ? dr.F_c * std::tanh(theta_dot / dr.w_c) : 0.0) + dr.F_v * theta_dot;
  }
  return tau;
}

Status inverse_dynamics(const Robot& robot, Data& data, const Vec3& f_ext) noexcept {
  data.chain = -1;
  if (!f_ext.allFinite()) return Status::NonFinite;
  const Vec3& g = robot.g;
  // Generalized force in platform coordinates (MODEL.md §3):
  // Q = (m_p + m_load)(ẍ − g) − f_e + Σ [m_l J_viᵀ (a_ci − g) + J_ωiᵀ (I_i ω̇_i + ω_i × I_i ω_i)],
  // with the link Jacobians applied as J_viᵀ x = (x + J_iᵀ (s_i·x))/2 and
  // J_ωiᵀ y = (z − J_iᵀ (s_i·z))/l_i, z = y × e_i: the J_iᵀ parts gather in Jᵀα.
  Vec3 Q = platform_mass(robot) * (data.P_ddot - g) - f_ext;
  Vec3 alpha;
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    const RodInertia I(ch, data.e[i]);
    const Vec3 x = ch.m_l * (0.5 * (data.P_ddot + data.d_ddot[i] * ch.s) - g);  // m_l (a_ci − g)
    const Vec3 z = (I * data.wd[i] + data.w[i].cross(I * data.w[i])).cross(data.e[i]) / ch.l;
    Q += 0.5 * x + z;
    alpha[i] = ch.s.dot(0.5 * x - z);
  }
  Q.noalias() += data.J.transpose() * alpha;
  // Belt force f = J⁻ᵀ Q + m_s(d̈ − g·s); motor torque τ = r f + J_m d̈ / r.
  const Vec3 fQ = data.Jinv.transpose() * Q;
  const Vec3 fe = data.Jinv.transpose() * f_ext;
  data.tau_friction = friction_torque(robot, data.d_dot);
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    const Drive& dr = robot.drive[i];
    const double f = fQ[i] + ch.m_s * (data.d_ddot[i] - g.dot(ch.s));
    data.tau[i] = dr.r * f + dr.J_m * data.d_ddot[i] / dr.r + data.tau_friction[i];
    data.tau_external[i] = -dr.r * fe[i];
  }
  if (!data.tau.allFinite()) return Status::Singular;
  return Status::Ok;
}

Status inverse_dynamics(const Robot& robot, Data& data, const Vec3& P, const Vec3& P_dot,
                        const Vec3& P_ddot, const Vec3& f_ext) noexcept {
  const Status st = kinematics(robot, data, P, P_dot, P_ddot);
  if (st != Status::Ok) return st;
  return inverse_dynamics(robot, data, f_ext);
}

void mass_matrix(const Robot& robot, Data& data) noexcept {
  // Λ = (m_p + m_load) E3 + Σ [m_l J_viᵀ J_vi + J_ωiᵀ I_i J_ωi]
  data.Lambda = platform_mass(robot) * Mat3::Identity();
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    const Mat3 sJ = ch.s * data.J.row(i);
    data.Jv[i] = 0.5 * (Mat3::Identity() + sJ);                            // J_vi = (E3 + s_i J_i)/2
    data.Jw[i] = skew(data.e[i]) * (Mat3::Identity() - sJ) / ch.l;         // J_ωi = skew(e_i)(E3 − s_i J_i)/l_i
    const RodInertia I(ch, data.e[i]);
    data.Lambda.noalias() += ch.m_l * (data.Jv[i].transpose() * data.Jv[i]);
    data.Lambda.noalias() += data.Jw[i].transpose() * (I * data.Jw[i]);
  }
  // M = R (J⁻ᵀ Λ J⁻¹ + diag m_s) + diag(J_m / r)
  data.M.noalias() = data.Jinv.transpose() * data.Lambda * data.Jinv;
  for (int i = 0; i < 3; ++i) {
    const Drive& dr = robot.drive[i];
    data.M.row(i) *= dr.r;
    data.M(i, i) += dr.r * robot.chain[i].m_s + dr.J_m / dr.r;
  }
}

void velocity_term(const Robot& robot, Data& data) noexcept {
  // With ẍ = J⁻¹(d̈ − u): a_ci = J_vi ẍ + s_i u_i/2 and ω̇_i = J_ωi ẍ − (e_i × s_i) u_i / l_i,
  // so the d̈-free part of Q is h = −Λ J⁻¹ u + Σ[m_l J_viᵀ s_i u_i/2 − J_ωiᵀ I_i (e_i × s_i) u_i/l_i
  // + J_ωiᵀ (ω_i × I_i ω_i)], and c = R J⁻ᵀ h (link Jacobians applied as in inverse_dynamics).
  Vec3 h = -data.Lambda * (data.Jinv * data.u);
  Vec3 alpha;
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    const RodInertia I(ch, data.e[i]);
    const double ui = data.u[i];
    const Vec3 x = (0.5 * ch.m_l * ui) * ch.s;
    const Vec3 y = I * data.e[i].cross(ch.s) * (-ui / ch.l) + data.w[i].cross(I * data.w[i]);
    const Vec3 z = y.cross(data.e[i]) / ch.l;
    h += 0.5 * x + z;
    alpha[i] = ch.s.dot(0.5 * x - z);
  }
  h.noalias() += data.J.transpose() * alpha;
  data.c.noalias() = data.Jinv.transpose() * h;
  for (int i = 0; i < 3; ++i) data.c[i] *= robot.drive[i].r;
}

void gravity_term(const Robot& robot, Data& data) noexcept {
  // τ at ẋ = ẍ = 0: Q_g = −(m_p + m_load) g − Σ m_l J_viᵀ g, G = R (J⁻ᵀ Q_g − m_s g·s).
  const Vec3& g = robot.g;
  Vec3 Qg = -platform_mass(robot) * g;
  Vec3 alpha;
  for (int i = 0; i < 3; ++i) {
    const double ml = robot.chain[i].m_l;
    Qg -= 0.5 * ml * g;
    alpha[i] = -0.5 * ml * robot.chain[i].s.dot(g);
  }
  Qg.noalias() += data.J.transpose() * alpha;
  const Vec3 f = data.Jinv.transpose() * Qg;
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    data.G[i] = robot.drive[i].r * (f[i] - ch.m_s * g.dot(ch.s));
  }
}

void joint_terms(const Robot& robot, Data& data) noexcept {
  mass_matrix(robot, data);
  velocity_term(robot, data);
  gravity_term(robot, data);
}

Status forward_dynamics(const Robot& robot, Data& data, const Vec3& d, const Vec3& d_dot, const Vec3& tau,
                        Vec3& d_ddot) noexcept {
  d_ddot.setZero();
  if (!tau.allFinite()) return Status::NonFinite;
  const Status st = joint_state(robot, data, d, d_dot);
  // Physics goes on through rail ends and small margins; only a pose that
  // does not exist (or a non-invertible J) stops it.
  if (st == Status::NonFinite || st == Status::Inconsistent || !data.Jinv.allFinite()) return st;
  joint_terms(robot, data);
  d_ddot = data.M.partialPivLu().solve(tau - data.c - data.G - friction_torque(robot, d_dot));
  return d_ddot.allFinite() ? Status::Ok : Status::Singular;
}

double kinetic_energy(const Robot& robot, const Data& data) noexcept {
  double T = 0.5 * platform_mass(robot) * data.P_dot.squaredNorm();
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    const Drive& dr = robot.drive[i];
    const Vec3 v_c = 0.5 * (data.P_dot + data.d_dot[i] * ch.s);
    const double theta_dot = data.d_dot[i] / dr.r;
    T += 0.5 * ch.m_s * data.d_dot[i] * data.d_dot[i] + 0.5 * ch.m_l * v_c.squaredNorm() +
         0.5 * data.w[i].dot(RodInertia(ch, data.e[i]) * data.w[i]) + 0.5 * dr.J_m * theta_dot * theta_dot;
  }
  return T;
}

double potential_energy(const Robot& robot, const Data& data) noexcept {
  Vec3 moment = platform_mass(robot) * data.P;  // Σ m_k x_k
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    const Vec3 F = ch.f0 + data.d[i] * ch.s;
    const Vec3 B = data.P + ch.b;
    moment += ch.m_s * F + ch.m_l * 0.5 * (F + B);
  }
  return -robot.g.dot(moment);
}

}  // namespace lindelta
