#include "lindelta/calibrate/frame.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace lindelta::calibrate {

RigidFrame fit_rigid(const std::vector<Vec3>& from, const std::vector<Vec3>& to, bool* mirrored) {
  const std::size_t n = std::min(from.size(), to.size());
  Vec3 ca = Vec3::Zero(), cb = Vec3::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    ca += from[k];
    cb += to[k];
  }
  ca /= static_cast<double>(n);
  cb /= static_cast<double>(n);
  Mat3 H = Mat3::Zero();
  for (std::size_t k = 0; k < n; ++k) H += (from[k] - ca) * (to[k] - cb).transpose();
  const Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const double det = (svd.matrixV() * svd.matrixU().transpose()).determinant();
  // A reflection fits better when the best orthogonal map has det −1 and the
  // smallest singular value is not negligible (the points are not planar).
  if (mirrored) *mirrored = det < 0 && svd.singularValues()[2] > 1e-6 * svd.singularValues()[0];
  Mat3 D = Mat3::Identity();
  D(2, 2) = det < 0 ? -1.0 : 1.0;
  RigidFrame f;
  f.R = svd.matrixV() * D * svd.matrixU().transpose();
  f.t = cb - f.R * ca;
  return f;
}

Vec3 rpy_of(const Mat3& R) {
  // R = Rz(y) Ry(p) Rx(r): R(2,0) = −sin p.
  const double p = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double r = std::atan2(R(2, 1), R(2, 2));
  const double y = std::atan2(R(1, 0), R(0, 0));
  return {r, p, y};
}

Mat3 skew(const Vec3& v) {
  Mat3 K;
  K << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return K;
}

Mat3 exp_so3(const Vec3& w) {
  const double th = w.norm();
  if (th < 1e-300) return Mat3::Identity();
  return Eigen::AngleAxisd(th, w / th).toRotationMatrix();
}

Mat3 left_jacobian_so3(const Vec3& w) {
  const double th = w.norm();
  const Mat3 K = skew(w);
  if (th < 1e-6) return Mat3::Identity() + 0.5 * K + K * K / 6.0;
  return Mat3::Identity() + (1 - std::cos(th)) / (th * th) * K + (th - std::sin(th)) / (th * th * th) * K * K;
}

}  // namespace lindelta::calibrate
