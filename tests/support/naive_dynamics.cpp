#include "support/naive_dynamics.hpp"

#include <Eigen/LU>
#include <cmath>

namespace lindelta::naive {
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
MatrixXd skew(const VectorXd& v) {
  MatrixXd S = MatrixXd::Zero(3, 3);
  S(0, 1) = -v(2), S(0, 2) = v(1);
  S(1, 0) = v(2), S(1, 2) = -v(0);
  S(2, 0) = -v(1), S(2, 1) = v(0);
  return S;
}
}  // namespace

NaiveRobot to_naive(const Robot& robot) {
  NaiveRobot n;
  n.f0 = n.s = n.b = MatrixXd::Zero(3, 3);
  n.l = n.m_s = n.m_l = n.r = n.J_m = VectorXd::Zero(3);
  for (int i = 0; i < 3; ++i) {
    const Chain& ch = robot.chain[i];
    n.f0.col(i) = ch.f0;
    n.s.col(i) = ch.s;
    n.b.col(i) = ch.b;
    n.l(i) = ch.l;
    n.m_s(i) = ch.m_s;
    n.m_l(i) = ch.m_l;
    n.r(i) = robot.drive[i].r;
    n.J_m(i) = robot.drive[i].J_m;
  }
  n.m_platform = robot.m_p + robot.m_load;
  n.g = robot.g;
  return n;
}

namespace {
// Inverse kinematics, link directions e (columns), J = J_d⁻¹ J_x and J_d; false if unreachable.
bool pose(const NaiveRobot& rb, const VectorXd& P, MatrixXd& e, MatrixXd& J, MatrixXd& Jd) {
  e = MatrixXd::Zero(3, 3);
  for (int i = 0; i < 3; ++i) {
    const VectorXd K = P + rb.b.col(i) - rb.f0.col(i);
    const double sigma = rb.s.col(i).dot(K);
    const double disc = sigma * sigma - K.squaredNorm() + rb.l(i) * rb.l(i);
    if (disc < 0) return false;
    const double d = sigma - std::sqrt(disc);
    e.col(i) = (K - d * rb.s.col(i)) / rb.l(i);
  }
  const MatrixXd Jx = e.transpose();
  Jd = MatrixXd::Zero(3, 3);
  for (int i = 0; i < 3; ++i) Jd(i, i) = e.col(i).dot(rb.s.col(i));
  J = Jd.inverse() * Jx;
  return true;
}
}  // namespace

MatrixXd mass_matrix(const NaiveRobot& rb, const VectorXd& P) {
  const MatrixXd E3 = MatrixXd::Identity(3, 3);
  MatrixXd e, J, Jd;
  if (!pose(rb, P, e, J, Jd)) return MatrixXd();
  MatrixXd Lambda = rb.m_platform * E3;
  for (int i = 0; i < 3; ++i) {
    const MatrixXd sJ = rb.s.col(i) * J.row(i);
    const MatrixXd Jv = (E3 + sJ) / 2.0;
    const MatrixXd Jw = skew(e.col(i)) * (E3 - sJ) / rb.l(i);
    const MatrixXd I = rb.m_l(i) * rb.l(i) * rb.l(i) / 12.0 * (E3 - e.col(i) * e.col(i).transpose());
    Lambda += rb.m_l(i) * Jv.transpose() * Jv + Jw.transpose() * I * Jw;
  }
  const MatrixXd Jinv = J.inverse();
  MatrixXd M = Jinv.transpose() * Lambda * Jinv;
  for (int i = 0; i < 3; ++i) {
    M.row(i) *= rb.r(i);
    M(i, i) += rb.r(i) * rb.m_s(i) + rb.J_m(i) / rb.r(i);
  }
  return M;
}

VectorXd inverse_dynamics(const NaiveRobot& rb, const VectorXd& P, const VectorXd& xd,
                          const VectorXd& xdd) {
  const MatrixXd E3 = MatrixXd::Identity(3, 3);
  MatrixXd e, J, Jd;
  if (!pose(rb, P, e, J, Jd)) return VectorXd();
  const MatrixXd Jinv = J.inverse();
  // Velocities and accelerations.
  const VectorXd d_dot = J * xd;
  VectorXd u(3);
  MatrixXd w(3, 3), wd(3, 3);
  for (int i = 0; i < 3; ++i) {
    const VectorXd rel = xd - d_dot(i) * rb.s.col(i);
    u(i) = rel.squaredNorm() / (rb.l(i) * Jd(i, i));
  }
  const VectorXd d_ddot = J * xdd + u;
  for (int i = 0; i < 3; ++i) {
    w.col(i) = skew(e.col(i)) * (xd - d_dot(i) * rb.s.col(i)) / rb.l(i);
    wd.col(i) = skew(e.col(i)) * (xdd - d_ddot(i) * rb.s.col(i)) / rb.l(i);
  }
  // Generalized force in platform coordinates.
  VectorXd Q = rb.m_platform * (xdd - rb.g);
  for (int i = 0; i < 3; ++i) {
    const MatrixXd sJ = rb.s.col(i) * J.row(i);
    const MatrixXd Jv = (E3 + sJ) / 2.0;
    const MatrixXd Jw = skew(e.col(i)) * (E3 - sJ) / rb.l(i);
    const MatrixXd I = rb.m_l(i) * rb.l(i) * rb.l(i) / 12.0 * (E3 - e.col(i) * e.col(i).transpose());
    const VectorXd a_c = (xdd + d_ddot(i) * rb.s.col(i)) / 2.0;
    const VectorXd Iw = I * w.col(i);
    Q += rb.m_l(i) * Jv.transpose() * (a_c - rb.g) +
         Jw.transpose() * (I * wd.col(i) + skew(w.col(i)) * Iw);
  }
  const VectorXd fQ = Jinv.transpose() * Q;
  VectorXd tau(3);
  for (int i = 0; i < 3; ++i) {
    const double f = fQ(i) + rb.m_s(i) * (d_ddot(i) - rb.g.dot(rb.s.col(i)));
    tau(i) = rb.r(i) * f + rb.J_m(i) * d_ddot(i) / rb.r(i);
  }
  return tau;
}

}  // namespace lindelta::naive
