#include "lindelta/model/kinematics.hpp"

#include <cmath>

#include "stage.hpp"

namespace lindelta {
namespace {

bool finite(const Vec3& v) noexcept { return v.allFinite(); }

// Sphere centres closer than this [m] (or collinear within it) define no pose.
constexpr double kDegenerate = 1e-12;

// Divisions are the costly operations here: each is done once, as a
// reciprocal, and then multiplied.

// Link unit vectors and transmission e_i·s_i for P and d already in data.
void link_directions(const Robot& robot, Data& data) noexcept {
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    data.e[i] = (data.P + ch.b - ch.f0 - data.d[i] * ch.s) * (1.0 / ch.l);
    data.es[i] = data.e[i].dot(ch.s);
  }
}

Status check_travel(const Robot& robot, Data& data) noexcept {
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    if (data.d[i] < ch.d_min || data.d[i] > ch.d_max) {
      data.chain = i;
      return Status::OutOfTravel;
    }
  }
  return Status::Ok;
}

}  // namespace

Status inverse_kinematics(const Robot& robot, Data& data, const Vec3& P) noexcept {
  data.chain = -1;
  stage::reset(data);
  if (!finite(P)) return Status::NonFinite;
  data.P = P;
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    const Vec3 K = P + ch.b - ch.f0;                        // K_i = P + b_i − f0_i
    const double sigma = ch.s.dot(K);                       // σ_i = s_i·K_i
    const double delta = sigma * sigma - K.squaredNorm() + ch.l * ch.l;  // Δ_i
    if (!(delta >= 0.0)) {
      data.chain = i;
      data.d[i] = std::numeric_limits<double>::quiet_NaN();
      return Status::Unreachable;
    }
    data.d[i] = sigma - std::sqrt(delta);                   // upper assembly mode
  }
  link_directions(robot, data);
  stage::reach(data, Stage::Position);
  return check_travel(robot, data);
}

Status forward_kinematics(const Robot& robot, Data& data, const Vec3& d) noexcept {
  data.chain = -1;
  stage::reset(data);
  if (!finite(d)) return Status::NonFinite;
  data.d = d;
  // Sphere centres C_i = F_i − b_i, radii l_i: |P − C_i| = l_i.
  Vec3 C[3];
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    C[i] = ch.f0 + d[i] * ch.s - ch.b;
  }
  const double l1 = robot.chain[0].l, l2 = robot.chain[1].l, l3 = robot.chain[2].l;
  // Trilateration in the frame (ex, ey, ez) spanned by the centres.
  const Vec3 c21 = C[1] - C[0], c31 = C[2] - C[0];
  const double d12 = c21.norm();
  if (!(d12 > kDegenerate)) return Status::Inconsistent;
  const Vec3 ex = c21 / d12;
  const double ix = ex.dot(c31);
  Vec3 ey = c31 - ix * ex;
  const double jy = ey.norm();
  if (!(jy > kDegenerate)) return Status::Inconsistent;  // centres collinear
  ey /= jy;
  Vec3 ez = ex.cross(ey);
  const double x = (l1 * l1 - l2 * l2 + d12 * d12) / (2.0 * d12);
  const double y = (l1 * l1 - l3 * l3 + ix * ix + jy * jy) / (2.0 * jy) - ix * x / jy;
  const double z2 = l1 * l1 - x * x - y * y;
  if (!(z2 >= 0.0)) return Status::Inconsistent;  // the spheres do not meet
  if (ez.z() > 0.0) ez = -ez;                       // the solution below the centres' plane
  data.P = C[0] + x * ex + y * ey + std::sqrt(z2) * ez;
  link_directions(robot, data);
  for (int i = 0; i < 3; ++i) {
    if (!(data.es[i] > 0.0)) {  // lower assembly mode: not the robot IK describes
      data.chain = i;
      return Status::Inconsistent;
    }
  }
  stage::reach(data, Stage::Position);
  return check_travel(robot, data);
}

Status jacobian(const Robot& robot, Data& data) noexcept {
  stage::require(data, Stage::Position, "jacobian");
  stage::reset(data);
  stage::reach(data, Stage::Position);
  data.chain = -1;
  for (int i = 0; i < 3; ++i) data.Jx.row(i) = data.e[i].transpose();
  // J = J_d⁻¹ J_x, J_d = diag(e_i·s_i): row J_i = e_iᵀ / (e_i·s_i).
  int worst = 0;
  for (int i = 0; i < 3; ++i) {
    if (data.es[i] < data.es[worst]) worst = i;
    data.J.row(i) = data.Jx.row(i) * (1.0 / data.es[i]);
  }
  data.margins.min_transmission = data.es[worst];
  data.margins.min_transmission_chain = worst;
  // J_x⁻¹ by cofactors: its columns are e_2 × e_3, e_3 × e_1, e_1 × e_2 over
  // det J_x = e_1·(e_2 × e_3); then J⁻¹ = J_x⁻¹ J_d scales column i by e_i·s_i.
  const Vec3 c0 = data.e[1].cross(data.e[2]), c1 = data.e[2].cross(data.e[0]), c2 = data.e[0].cross(data.e[1]);
  const double det_Jx = data.e[0].dot(c0);
  data.margins.det_Jx = std::abs(det_Jx);
  if (data.margins.det_Jx > 0.0 && data.es.minCoeff() > 0.0) {
    const double inv = 1.0 / det_Jx;
    data.Jinv.col(0) = (data.es[0] * inv) * c0;
    data.Jinv.col(1) = (data.es[1] * inv) * c1;
    data.Jinv.col(2) = (data.es[2] * inv) * c2;
    stage::reach(data, Stage::Jacobian);
  } else {
    data.Jinv.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  if (!(data.margins.min_transmission >= robot.singular.min_transmission)) {
    data.chain = worst;
    return Status::Singular;
  }
  if (!(data.margins.det_Jx >= robot.singular.min_det_Jx)) return Status::Singular;
  return Status::Ok;
}

Status velocity(const Robot& robot, Data& data, const Vec3& P_dot) noexcept {
  stage::require(data, Stage::Jacobian, "velocity");
  stage::lose(data, Stage::Velocity);
  stage::lose(data, Stage::Acceleration);
  data.chain = -1;
  if (!finite(P_dot)) return Status::NonFinite;
  data.P_dot = P_dot;
  data.d_dot = data.J * P_dot;  // ḋ = J ẋ
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    const Vec3 rel = P_dot - data.d_dot[i] * ch.s;           // l_i ė_i
    const double q = 1.0 / (ch.l * data.es[i]);
    data.w[i] = data.e[i].cross(rel) * (q * data.es[i]);  // ω_i = e_i × (ẋ − ḋ_i s_i)/l_i
    data.u[i] = rel.squaredNorm() * q;                    // u_i = |ẋ − ḋ_i s_i|²/(l_i e_i·s_i)
  }
  stage::reach(data, Stage::Velocity);
  return Status::Ok;
}

Status acceleration(const Robot& robot, Data& data, const Vec3& P_ddot) noexcept {
  stage::require(data, Stage::Velocity, "acceleration");
  stage::lose(data, Stage::Acceleration);
  data.chain = -1;
  if (!finite(P_ddot)) return Status::NonFinite;
  data.P_ddot = P_ddot;
  data.d_ddot = data.J * P_ddot + data.u;  // d̈ = J ẍ + u
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    data.wd[i] = data.e[i].cross(P_ddot - data.d_ddot[i] * ch.s) * (1.0 / ch.l);  // ω̇_i
  }
  stage::reach(data, Stage::Acceleration);
  return Status::Ok;
}

Status kinematics(const Robot& robot, Data& data, const Vec3& P, const Vec3& P_dot,
                  const Vec3& P_ddot) noexcept {
  if (!finite(P_dot) || !finite(P_ddot)) {
    data.chain = -1;
    stage::reset(data);
    return Status::NonFinite;
  }
  Status st = inverse_kinematics(robot, data, P);
  if (st != Status::Ok) return st;
  if ((st = jacobian(robot, data)) != Status::Ok) return st;
  velocity(robot, data, P_dot);
  return acceleration(robot, data, P_ddot);
}

Status joint_state(const Robot& robot, Data& data, const Vec3& d, const Vec3& d_dot) noexcept {
  if (!finite(d_dot)) {
    data.chain = -1;
    stage::reset(data);
    return Status::NonFinite;
  }
  // Out of travel or a small margin is reported, but the state is still
  // filled: a controller must be able to brake a robot that is already there.
  const Status fk = forward_kinematics(robot, data, d);
  if (fk == Status::NonFinite || fk == Status::Inconsistent) return fk;
  const int fk_chain = data.chain;
  const Status jac = jacobian(robot, data);
  const int jac_chain = data.chain;
  if (!data.Jinv.allFinite()) return Status::Singular;
  velocity(robot, data, data.Jinv * d_dot);  // ẋ = J⁻¹ ḋ
  data.d_dot = d_dot;                           // exact, not re-multiplied
  if (fk != Status::Ok) {
    data.chain = fk_chain;
    return fk;
  }
  data.chain = jac_chain;
  return jac;
}

}  // namespace lindelta
