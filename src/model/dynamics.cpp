#include "lindelta/model/dynamics.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "lindelta/model/kinematics.hpp"
#include "stage.hpp"

namespace lindelta {
namespace {

// Each link is a slender rod (a line mass m_l from F_i to B_i): its inertia
// and weight do the same virtual work as end forces m_l(F̈/3 + B̈/6 − g/2) at
// F_i and m_l(F̈/6 + B̈/3 − g/2) at B_i, exactly (docs/model.md §4.3). With
// F̈_i = d̈_i s_i and B̈_i = ẍ, the robot's masses collapse into a few sums:
struct Masses {
  double platform;  // m_p + m_load
  double eff;       // m_p + m_load + Σ m_l/3: ẍ's coefficient in Q
  double weight;    // m_p + m_load + Σ m_l/2: g's coefficient in Q
  Masses(const Robot& robot) noexcept : platform(robot.m_p + robot.m_load), eff(platform), weight(platform) {
    for (const Chain& ch : robot.chain) {
      eff += ch.m_l * (1.0 / 3);
      weight += ch.m_l * 0.5;
    }
  }
};

// Diagonal of M_d beyond the platform's share: slider, rod end, rotor (J_m/r²).
double axis_inertia(const Chain& ch, const Drive& dr) noexcept {
  return ch.m_s + ch.m_l * (1.0 / 3) + dr.J_m / (dr.r * dr.r);
}

}  // namespace

Vec3 friction_torque(const Robot& robot, const Vec3& d_dot) noexcept {
  Vec3 tau;
  for (int i = 0; i < 3; ++i) {
    const Drive& dr = robot.drive[i];
    if (dr.F_c == 0.0 && dr.F_v == 0.0) {
      tau[i] = 0.0;
      continue;
    }
    const double theta_dot = d_dot[i] / dr.r;
    // τ_f = F_c sign(θ̇) + F_v θ̇, sign smoothed over |θ̇| ≲ w_c.
    tau[i] = (dr.F_c != 0.0 ? dr.F_c * std::tanh(theta_dot / dr.w_c) : 0.0) + dr.F_v * theta_dot;
  }
  return tau;
}

Status inverse_dynamics(const Robot& robot, Data& data, const Vec3& f_ext) noexcept {
  stage::require(data, Stage::Acceleration, "inverse_dynamics");
  data.chain = -1;
  if (!f_ext.allFinite()) return Status::NonFinite;
  const Vec3& g = robot.g;
  const Masses m(robot);
  // Generalized force on the platform:
  // Q = (m_p + m_load)(ẍ − g) − f_e + Σ m_l (ẍ/3 + d̈_i s_i/6 − g/2).
  Vec3 Q = m.eff * data.P_ddot - m.weight * g - f_ext;
  for (int i = 0; i < 3; ++i) Q += (robot.chain[i].m_l * data.d_ddot[i] * (1.0 / 6)) * robot.chain[i].s;
  // Belt force f_i = (J⁻ᵀQ)_i + m_s(d̈_i − g·s_i) + m_l(d̈_i/3 + s_i·ẍ/6 − g·s_i/2);
  // motor torque τ_i = r f_i + J_m d̈_i / r.
  const Vec3 fQ = data.Jinv.transpose() * Q;
  data.tau_friction = friction_torque(robot, data.d_dot);
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    const Drive& dr = robot.drive[i];
    const double gs = g.dot(ch.s), a = data.d_ddot[i];
    const double f = fQ[i] + ch.m_s * (a - gs) + ch.m_l * (a * (1.0 / 3) + ch.s.dot(data.P_ddot) * (1.0 / 6) - 0.5 * gs);
    data.tau[i] = dr.r * f + dr.J_m * a * (1.0 / dr.r) + data.tau_friction[i];
  }
  if (f_ext.isZero()) {
    data.tau_external.setZero();
  } else {
    const Vec3 fe = data.Jinv.transpose() * f_ext;
    for (int i = 0; i < 3; ++i) data.tau_external[i] = -robot.drive[i].r * fe[i];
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
  stage::require(data, Stage::Jacobian, "mass_matrix");
  // With ẍ = A(d̈ − u), A = J⁻¹ (columns a_k), S = [s_1 s_2 s_3], L = diag(m_l/6):
  // M_d = m_eff AᵀA + N + Nᵀ + diag(m_s + m_l/3 + J_m/r²), N = L SᵀA, N_ik = (m_l,i/6) s_i·a_k.
  // Symmetric: the six entries j ≤ k are computed, the other three copied.
  const Mat3& A = data.Jinv;
  const double m_eff = Masses(robot).eff;
  Mat3 N;
  for (int i = 0; i < 3; ++i) N.row(i) = (robot.chain[i].m_l * (1.0 / 6)) * (robot.chain[i].s.transpose() * A);
  Mat3& M_d = data.M_d;
  for (int j = 0; j < 3; ++j) {
    for (int k = j; k < 3; ++k) M_d(j, k) = m_eff * A.col(j).dot(A.col(k)) + N(j, k) + N(k, j);
    M_d(j, j) += axis_inertia(robot.chain[j], robot.drive[j]);
  }
  M_d(1, 0) = M_d(0, 1);
  M_d(2, 0) = M_d(0, 2);
  M_d(2, 1) = M_d(1, 2);
  // M = R M_d: motor torque per slider acceleration.
  for (int i = 0; i < 3; ++i) data.M.row(i) = robot.drive[i].r * M_d.row(i);
  stage::reach(data, Stage::Inertia);
}

void velocity_term(const Robot& robot, Data& data) noexcept {
  stage::require(data, Stage::Velocity, "velocity_term");
  // The d̈-free part of the belt forces, ẍ = −A u: c_d = −(m_eff Aᵀ + L Sᵀ) A u, c = R c_d.
  const Vec3 xu = data.Jinv * data.u;
  const Vec3 h = data.Jinv.transpose() * (Masses(robot).eff * xu);
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    data.c[i] = -robot.drive[i].r * (h[i] + ch.m_l * (1.0 / 6) * ch.s.dot(xu));
  }
}

void gravity_term(const Robot& robot, Data& data) noexcept {
  stage::require(data, Stage::Jacobian, "gravity_term");
  // τ at ẋ = ẍ = 0: G_d = −Aᵀ(m_p + m_load + Σ m_l/2) g − (m_s + m_l/2) g·s, G = R G_d.
  const Vec3& g = robot.g;
  const Vec3 f = data.Jinv.transpose() * (Masses(robot).weight * g);
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    data.G[i] = -robot.drive[i].r * (f[i] + (ch.m_s + 0.5 * ch.m_l) * g.dot(ch.s));
  }
}

void joint_terms(const Robot& robot, Data& data) noexcept {
  mass_matrix(robot, data);
  velocity_term(robot, data);
  gravity_term(robot, data);
}

Mat3 motor_inertia(const Robot& robot, const Data& data) noexcept {
  stage::require(data, Stage::Inertia, "motor_inertia");
  Mat3 M;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M(i, j) = robot.drive[i].r * data.M_d(i, j) * robot.drive[j].r;
  return M;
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
  // M d̈ = b with M = R M_d: M_d d̈ = R⁻¹ b, symmetric positive definite.
  const Vec3 b = tau - data.c - data.G - friction_torque(robot, d_dot);
  Vec3 f;
  for (int i = 0; i < 3; ++i) f[i] = b[i] / robot.drive[i].r;
  const Eigen::LLT<Mat3> llt(data.M_d);
  if (llt.info() != Eigen::Success) return Status::Singular;
  d_ddot = llt.solve(f);
  return d_ddot.allFinite() ? Status::Ok : Status::Singular;
}

double kinetic_energy(const Robot& robot, const Data& data) noexcept {
  stage::require(data, Stage::Velocity, "kinetic_energy");
  double T = 0.5 * (robot.m_p + robot.m_load) * data.P_dot.squaredNorm();
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    const Drive& dr = robot.drive[i];
    // Link: translation of its centre plus rotation, I_i = (m_l l²/12)(E3 − e eᵀ).
    const Vec3 v_c = 0.5 * (data.P_dot + data.d_dot[i] * ch.s);
    const Vec3& w = data.w[i];
    const double Iw2 = ch.m_l * ch.l * ch.l / 12.0 * (w.squaredNorm() - std::pow(w.dot(data.e[i]), 2));
    const double theta_dot = data.d_dot[i] / dr.r;
    T += 0.5 * ch.m_s * data.d_dot[i] * data.d_dot[i] + 0.5 * ch.m_l * v_c.squaredNorm() + 0.5 * Iw2 +
         0.5 * dr.J_m * theta_dot * theta_dot;
  }
  return T;
}

double potential_energy(const Robot& robot, const Data& data) noexcept {
  stage::require(data, Stage::Position, "potential_energy");
  Vec3 moment = (robot.m_p + robot.m_load) * data.P;  // Σ m_k x_k
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    const Vec3 F = ch.f0 + data.d[i] * ch.s;
    const Vec3 B = data.P + ch.b;
    moment += ch.m_s * F + ch.m_l * 0.5 * (F + B);
  }
  return -robot.g.dot(moment);
}

}  // namespace lindelta
