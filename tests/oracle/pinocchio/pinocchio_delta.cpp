#include "pinocchio_delta.hpp"

#include <Eigen/LU>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>

namespace lindelta::oracle {
namespace pin = pinocchio;

namespace {
constexpr int nv = 12;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Mat12 = Eigen::Matrix<double, 12, 12>;
using Vec9 = Eigen::Matrix<double, 9, 1>;
using Vec12 = Eigen::Matrix<double, 12, 1>;

// A rail frame: x along the rail s, y a normal n ⊥ s (toward +z where possible),
// z = s × n. The universal joint's first axis is z, so the gimbal lock (rod along
// ±z) needs e·s = 0, a dead point lindelta never reaches.
Mat3 rail_frame(const Vec3& s) {
  Vec3 up = Vec3::UnitZ();
  if (std::abs(s.dot(up)) > 0.9) up = Vec3::UnitX();
  const Vec3 n = (up - up.dot(s) * s).normalized();
  Mat3 R;
  R.col(0) = s;
  R.col(1) = n;
  R.col(2) = s.cross(n);
  return R;
}
}  // namespace

struct PinocchioDelta::Impl {
  Robot robot;
  // Filled by build(), so declared (and initialized) before the model.
  std::array<Mat3, 3> rail{};
  std::array<int, 3> v_slider{}, v_u1{}, v_u2{};
  std::array<pin::FrameIndex, 3> tip{}, joint_pt{};
  pin::Model model;
  pin::Data data;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nv), v = Eigen::VectorXd::Zero(nv),
                  a = Eigen::VectorXd::Zero(nv), zero = Eigen::VectorXd::Zero(nv);
  Eigen::Matrix<double, 6, Eigen::Dynamic> Jf = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, nv);
  Eigen::Matrix<double, 9, nv> K = Eigen::Matrix<double, 9, nv>::Zero();  // closure Jacobian
  Vec9 drift = Vec9::Zero();                                               // K̇ q̇
  Mat9 KD = Mat9::Zero();
  Eigen::PartialPivLU<Mat9> lu9{9};
  Mat12 A = Mat12::Zero();
  Eigen::PartialPivLU<Mat12> lu12{12};
  std::array<int, 3> indep{};
  std::array<int, 9> dep{};
  double closure = 0;

  Impl(const Robot& r, Joints joints) : robot(r), model(build(r, joints)), data(model) {
    for (int i = 0; i < 3; ++i) rail[i] = rail_frame(r.chain[i].s);
  }

  pin::Model build(const Robot& r, Joints joints) {
    for (int i = 0; i < 3; ++i) {
      const Chain& ch = r.chain[i];
      if (!(std::abs(ch.s.norm() - 1.0) < 1e-9) || !(ch.l > 0) || !(r.drive[i].r > 0))
        throw std::invalid_argument("PinocchioDelta: chain " + std::to_string(i) +
                                    " needs a unit rail direction, l > 0 and r > 0");
    }
    const bool compact = joints == Joints::Compact;
    pin::Model m;
    pin::JointIndex pz;
    if (compact) {
      pz = m.addJoint(0, pin::JointModelTranslation(), pin::SE3::Identity(), "platform");
    } else {
      const auto px = m.addJoint(0, pin::JointModelPX(), pin::SE3::Identity(), "platform_x");
      const auto py = m.addJoint(px, pin::JointModelPY(), pin::SE3::Identity(), "platform_y");
      pz = m.addJoint(py, pin::JointModelPZ(), pin::SE3::Identity(), "platform_z");
    }
    // The platform only translates: a point mass at P is all of it.
    m.appendBodyToJoint(pz, pin::Inertia(r.m_p + r.m_load, Vec3::Zero(), Mat3::Zero()));
    for (int i = 0; i < 3; ++i) {
      const Chain& ch = r.chain[i];
      const std::string k = std::to_string(i + 1);
      const Mat3 R = rail_frame(ch.s);
      const auto js = m.addJoint(0, pin::JointModelPX(), pin::SE3(R, ch.f0), "slider_" + k);
      m.appendBodyToJoint(js, pin::Inertia(ch.m_s, Vec3::Zero(), Mat3::Zero()));
      // Universal joint: R = R_z(q1) R_y(q2) in the rail frame either way.
      pin::JointIndex j2;
      if (compact) {
        j2 = m.addJoint(js, pin::JointModelUniversal(Vec3::UnitZ(), Vec3::UnitY()), pin::SE3::Identity(), "u_" + k);
        v_u1[i] = m.joints[j2].idx_v();
        v_u2[i] = v_u1[i] + 1;
      } else {
        const auto j1 = m.addJoint(js, pin::JointModelRZ(), pin::SE3::Identity(), "u1_" + k);
        j2 = m.addJoint(j1, pin::JointModelRY(), pin::SE3::Identity(), "u2_" + k);
        v_u1[i] = m.joints[j1].idx_v();
        v_u2[i] = m.joints[j2].idx_v();
      }
      // Rod along local x from the slider joint centre F_i; slender: no inertia about its axis.
      const double Ic = ch.m_l * ch.l * ch.l / 12.0;
      m.appendBodyToJoint(j2, pin::Inertia(ch.m_l, Vec3(ch.l / 2, 0, 0), Vec3(0, Ic, Ic).asDiagonal().toDenseMatrix()));
      tip[i] = m.addFrame(pin::Frame("tip_" + k, j2, pin::SE3(Mat3::Identity(), Vec3(ch.l, 0, 0)), pin::OP_FRAME));
      joint_pt[i] = m.addFrame(pin::Frame("platform_joint_" + k, pz, pin::SE3(Mat3::Identity(), ch.b), pin::OP_FRAME));
      v_slider[i] = m.joints[js].idx_v();
    }
    // solve_platform relies on this layout: platform 0..2, chain i's joints contiguous.
    if (m.nv != nv || m.nq != nv || m.joints[pz].idx_v() + m.joints[pz].nv() != 3)
      throw std::logic_error("PinocchioDelta: unexpected tree layout");
    for (int i = 0; i < 3; ++i)
      if (v_u1[i] != v_slider[i] + 1 || v_u2[i] != v_slider[i] + 2)
        throw std::logic_error("PinocchioDelta: unexpected tree layout");
    m.gravity = pin::Motion(r.g, Vec3::Zero());
    return m;
  }

  bool configure(const Vec3& P) noexcept {
    if (!P.allFinite()) return false;
    q.head<3>() = P;
    for (int i = 0; i < 3; ++i) {
      const Chain& ch = robot.chain[i];
      // |P + b − (f0 + d s)| = l, the root with the slider above its platform joint.
      const Vec3 k = P + ch.b - ch.f0;
      const double sigma = ch.s.dot(k);
      const double disc = sigma * sigma - k.squaredNorm() + ch.l * ch.l;
      if (!(disc >= 0)) return false;
      const double d = sigma - std::sqrt(disc);
      const Vec3 e = rail[i].transpose() * ((k - d * ch.s) / ch.l);  // rod direction, rail frame
      // e = R_z(q1) R_y(q2) x̂ = (cos q1 cos q2, sin q1 cos q2, −sin q2).
      q[v_slider[i]] = d;
      q[v_u1[i]] = std::atan2(e.y(), e.x());
      q[v_u2[i]] = std::atan2(-e.z(), std::hypot(e.x(), e.y()));
    }
    pin::computeJointJacobians(model, data, q);
    K.setZero();
    closure = 0;
    for (int i = 0; i < 3; ++i) {
      // getFrameJacobian writes only the columns of the frame's supporting joints.
      Jf.setZero();
      pin::getFrameJacobian(model, data, tip[i], pin::LOCAL_WORLD_ALIGNED, Jf);
      K.middleRows<3>(3 * i) = Jf.topRows<3>();
      Jf.setZero();
      pin::getFrameJacobian(model, data, joint_pt[i], pin::LOCAL_WORLD_ALIGNED, Jf);
      K.middleRows<3>(3 * i) -= Jf.topRows<3>();
      closure = std::max(closure, (data.oMf[tip[i]].translation() - data.oMf[joint_pt[i]].translation()).norm());
    }
    return true;
  }

  // Split the 12 velocities into 3 independent (given) and 9 dependent ones.
  void choose_independent(const std::array<int, 3>& ind) noexcept {
    indep = ind;
    int n = 0;
    for (int c = 0; c < nv; ++c)
      if (c != ind[0] && c != ind[1] && c != ind[2]) dep[n++] = c;
    for (int j = 0; j < 9; ++j) KD.col(j) = K.col(dep[j]);
    lu9.compute(KD);
  }

  Vec9 rhs_independent(const Eigen::VectorXd& x) const noexcept {
    Vec9 r = Vec9::Zero();
    for (int k = 0; k < 3; ++k) r -= K.col(indep[k]) * x[indep[k]];
    return r;
  }

  // q̇ and q̈ consistent with the closure, RNEA, then slider forces and multipliers.
  Vec3 solve(const Vec3& vi, const Vec3& ai) noexcept {
    for (int k = 0; k < 3; ++k) v[indep[k]] = vi[k], a[indep[k]] = ai[k];
    const Vec9 vd = lu9.solve(rhs_independent(v));
    for (int j = 0; j < 9; ++j) v[dep[j]] = vd[j];
    pin::forwardKinematics(model, data, q, v, zero);
    for (int i = 0; i < 3; ++i)
      drift.segment<3>(3 * i) =
          pin::getFrameClassicalAcceleration(model, data, tip[i], pin::LOCAL_WORLD_ALIGNED).linear() -
          pin::getFrameClassicalAcceleration(model, data, joint_pt[i], pin::LOCAL_WORLD_ALIGNED).linear();
    const Vec9 ad = lu9.solve(rhs_independent(a) - drift);
    for (int j = 0; j < 9; ++j) a[dep[j]] = ad[j];
    const Eigen::VectorXd& tau_tree = pin::rnea(model, data, q, v, a);
    // Generalized forces = slider forces on the actuated joints + closure reactions.
    A.setZero();
    for (int i = 0; i < 3; ++i) A(v_slider[i], i) = 1.0;
    A.rightCols<9>() = K.transpose();
    lu12.compute(A);
    const Vec12 x = lu12.solve(Vec12(tau_tree));
    Vec3 tau;
    for (int i = 0; i < 3; ++i) {
      const Drive& dr = robot.drive[i];
      tau[i] = dr.r * x[i] + dr.J_m * a[v_slider[i]] / dr.r;
    }
    return tau;
  }

  // The benchmark's route, the same equations exploiting the structure: with the
  // platform independent each chain's closure involves only its own three joints,
  // K = [−D_i | C_i] per chain, so q̇_i = C_i⁻¹ D_i ẋ, and projecting the RNEA
  // forces on the closure null space q̇ = N ẋ leaves Jᵀ f = Nᵀ τ_tree (3×3 solves only).
  Vec3 solve_platform(const Vec3& xd, const Vec3& xdd) noexcept {
    std::array<Mat3, 3> CinvD;
    Mat3 J;
    v.head<3>() = xd;
    for (int i = 0; i < 3; ++i) {
      const Mat3 C = K.block<3, 3>(3 * i, v_slider[i]);
      const Mat3 D = -K.block<3, 3>(3 * i, 0);
      CinvD[i] = C.partialPivLu().solve(D);
      v.segment<3>(v_slider[i]) = CinvD[i] * xd;
      J.row(i) = CinvD[i].row(0);
    }
    pin::forwardKinematics(model, data, q, v, zero);
    a.head<3>() = xdd;
    for (int i = 0; i < 3; ++i) {
      const Vec3 drift_i =
          pin::getFrameClassicalAcceleration(model, data, tip[i], pin::LOCAL_WORLD_ALIGNED).linear() -
          pin::getFrameClassicalAcceleration(model, data, joint_pt[i], pin::LOCAL_WORLD_ALIGNED).linear();
      const Mat3 C = K.block<3, 3>(3 * i, v_slider[i]);
      a.segment<3>(v_slider[i]) = CinvD[i] * xdd - C.partialPivLu().solve(drift_i);
    }
    const Eigen::VectorXd& tau_tree = pin::rnea(model, data, q, v, a);
    Vec3 Ntau = tau_tree.head<3>();
    for (int i = 0; i < 3; ++i) Ntau += CinvD[i].transpose() * tau_tree.segment<3>(v_slider[i]);
    const Vec3 f = J.transpose().partialPivLu().solve(Ntau);
    Vec3 tau;
    for (int i = 0; i < 3; ++i) {
      const Drive& dr = robot.drive[i];
      tau[i] = dr.r * f[i] + dr.J_m * a[v_slider[i]] / dr.r;
    }
    return tau;
  }
};

PinocchioDelta::PinocchioDelta(const Robot& robot, Joints joints)
    : impl_(std::make_unique<Impl>(robot, joints)) {}
PinocchioDelta::~PinocchioDelta() = default;

bool PinocchioDelta::set_position(const Vec3& P) noexcept { return impl_->configure(P); }

Vec3 PinocchioDelta::torque(const Vec3& xd, const Vec3& xdd) noexcept {
  impl_->choose_independent({0, 1, 2});
  return impl_->solve(xd, xdd);
}

Vec3 PinocchioDelta::torque_joint(const Vec3& d_dot, const Vec3& d_ddot) noexcept {
  impl_->choose_independent(impl_->v_slider);
  return impl_->solve(d_dot, d_ddot);
}

bool PinocchioDelta::inverse_dynamics(const Vec3& P, const Vec3& xd, const Vec3& xdd, Vec3& tau) noexcept {
  if (!impl_->configure(P)) return false;
  tau = impl_->solve_platform(xd, xdd);
  return tau.allFinite();
}

Mat3 PinocchioDelta::mass_matrix() noexcept {
  Impl& m = *impl_;
  m.choose_independent(m.v_slider);
  // Null space of K parametrized by ḋ: q̇ = N ḋ.
  Eigen::Matrix<double, nv, 3> N = Eigen::Matrix<double, nv, 3>::Zero();
  for (int k = 0; k < 3; ++k) {
    N(m.v_slider[k], k) = 1.0;
    const Vec9 col = m.lu9.solve(-m.K.col(m.v_slider[k]));
    for (int j = 0; j < 9; ++j) N(m.dep[j], k) = col[j];
  }
  pin::crba(m.model, m.data, m.q);
  m.data.M.triangularView<Eigen::StrictlyLower>() = m.data.M.transpose().triangularView<Eigen::StrictlyLower>();
  Mat3 M = N.transpose() * m.data.M * N;
  for (int i = 0; i < 3; ++i) {
    const Drive& dr = m.robot.drive[i];
    M.row(i) *= dr.r;
    M(i, i) += dr.J_m / dr.r;
  }
  return M;
}

void PinocchioDelta::set_gravity(const Vec3& g) noexcept {
  impl_->robot.g = g;
  impl_->model.gravity = pin::Motion(g, Vec3::Zero());
}

Vec3 PinocchioDelta::slider_position() const noexcept {
  Vec3 d;
  for (int i = 0; i < 3; ++i) d[i] = impl_->q[impl_->v_slider[i]];
  return d;
}
Vec3 PinocchioDelta::slider_velocity() const noexcept {
  Vec3 d;
  for (int i = 0; i < 3; ++i) d[i] = impl_->v[impl_->v_slider[i]];
  return d;
}
Vec3 PinocchioDelta::slider_acceleration() const noexcept {
  Vec3 d;
  for (int i = 0; i < 3; ++i) d[i] = impl_->a[impl_->v_slider[i]];
  return d;
}
Vec3 PinocchioDelta::platform_acceleration() const noexcept { return impl_->a.head<3>(); }
double PinocchioDelta::closure_residual() const noexcept { return impl_->closure; }
double PinocchioDelta::velocity_residual() const noexcept {
  return (impl_->K * impl_->v).cwiseAbs().maxCoeff();
}
double PinocchioDelta::acceleration_residual() noexcept {
  Impl& m = *impl_;
  pin::forwardKinematics(m.model, m.data, m.q, m.v, m.a);
  double worst = 0;
  for (int i = 0; i < 3; ++i) {
    const Vec3 rel = pin::getFrameClassicalAcceleration(m.model, m.data, m.tip[i], pin::LOCAL_WORLD_ALIGNED).linear() -
                     pin::getFrameClassicalAcceleration(m.model, m.data, m.joint_pt[i], pin::LOCAL_WORLD_ALIGNED).linear();
    worst = std::max(worst, rel.cwiseAbs().maxCoeff());
  }
  return worst;
}

}  // namespace lindelta::oracle
