#include "lindelta/trajectory/kinematic_limits.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"

namespace lindelta {

namespace {

// ρ of a symmetric 3×3 quadratic form given by its values q(v) on the basis
// and the sums of pairs: Q_ab = (q(e_a + e_b) − q(e_a) − q(e_b)) / 2.
double spectral_radius(const double qa[3], const double qab[3]) {
  Mat3 Q;
  for (int a = 0; a < 3; ++a) Q(a, a) = qa[a];
  const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  for (int k = 0; k < 3; ++k) {
    const int a = pairs[k][0], b = pairs[k][1];
    Q(a, b) = Q(b, a) = 0.5 * (qab[k] - qa[a] - qa[b]);
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> es(Q, Eigen::EigenvaluesOnly);
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace

WorkspaceEnvelope::WorkspaceEnvelope(const Robot& robot, const MotionLimits& lim, const Vec3& lo, const Vec3& hi,
                                     double step) {
  v_max_ = std::numeric_limits<double>::infinity();
  Data data;
  const Vec3 zero = Vec3::Zero();
  const Vec3 basis[6] = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 0), Vec3(1, 0, 1), Vec3(0, 1, 1)};
  for (double x = lo.x(); x <= hi.x() + 1e-9; x += step)
    for (double y = lo.y(); y <= hi.y() + 1e-9; y += step)
      for (double z = lo.z(); z <= hi.z() + 1e-9; z += step) {
        const Vec3 P(x, y, z);
        if (inverse_dynamics(robot, data, P, zero, zero) != Status::Ok) continue;  // out of reach, travel, margins
        const Vec3 G = data.tau;
        const Mat3 J = data.J;
        // (M J) column j = τ(P, 0, e_j) − G; q(v) = τ(P, v, 0) − G and u(v).
        Mat3 MJ;
        for (int j = 0; j < 3; ++j) {
          inverse_dynamics(robot, data, P, zero, basis[j]);
          MJ.col(j) = data.tau - G;
        }
        double h[6][3], u[6][3];
        for (int k = 0; k < 6; ++k) {
          inverse_dynamics(robot, data, P, basis[k], zero);
          for (int i = 0; i < 3; ++i) {
            h[k][i] = data.tau[i] - G[i];
            u[k][i] = data.d_ddot[i];
          }
        }
        const int id = static_cast<int>(where_.size());
        where_.push_back(P);
        ++points_;
        for (int i = 0; i < 3; ++i) {
          const double qa_h[3] = {h[0][i], h[1][i], h[2][i]}, qab_h[3] = {h[3][i], h[4][i], h[5][i]};
          const double qa_u[3] = {u[0][i], u[1][i], u[2][i]}, qab_u[3] = {u[3][i], u[4][i], u[5][i]};
          const double rho_h = spectral_radius(qa_h, qab_h), rho_u = spectral_radius(qa_u, qab_u);
          const double nJ = J.row(i).norm(), nMJ = MJ.row(i).norm();
          v_max_ = std::min(v_max_, lim.max_velocity / nJ);
          bounds_.push_back({static_cast<float>(nJ), static_cast<float>(rho_u), static_cast<float>(lim.max_acceleration), id});
          bounds_.push_back({static_cast<float>(nMJ), static_cast<float>(rho_h),
                             static_cast<float>(lim.max_torque[i] - std::abs(G[i])), id});
        }
      }
  if (points_ == 0) v_max_ = 0;
}

double WorkspaceEnvelope::max_acceleration(double v) const noexcept {
  if (!(v <= v_max_) || points_ == 0) return 0;
  double a = std::numeric_limits<double>::infinity();
  for (const Bound& b : bounds_) a = std::min(a, (static_cast<double>(b.gamma) - v * v * b.beta) / b.alpha);
  return std::max(0.0, a);
}

Vec3 WorkspaceEnvelope::worst_point(double v) const noexcept {
  double a = std::numeric_limits<double>::infinity();
  int at = -1;
  for (const Bound& b : bounds_) {
    const double c = (static_cast<double>(b.gamma) - v * v * b.beta) / b.alpha;
    if (c < a) a = c, at = b.point;
  }
  return at >= 0 ? where_[static_cast<std::size_t>(at)] : Vec3::Zero();
}

}  // namespace lindelta
