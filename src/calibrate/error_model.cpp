#include "lindelta/calibrate/error_model.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>

#include "lindelta/model/data.hpp"
#include "lindelta/model/kinematics.hpp"

namespace lindelta::calibrate {
namespace {

constexpr const char* kChainNames[kChainParams] = {"f0_{}x", "f0_{}y", "f0_{}z", "s_{}a", "s_{}b",
                                                   "b_{}x",  "b_{}y",  "b_{}z",  "l_{}",  "home_{}"};
constexpr const char* kFrameNames[kFrameParams] = {"t_x", "t_y", "t_z", "r_x", "r_y", "r_z"};

bool is_angle(int j) {
  if (j >= kGeometryParams) return j >= kFrameR;
  const int k = j % kChainParams;
  return k == SA || k == SB;
}

// normalise(s0 + a u + b w) and its derivatives along a and b.
Vec3 direction(const Vec3& s0, const Vec3& u, const Vec3& w, double a, double b, Vec3* ds_da = nullptr,
               Vec3* ds_db = nullptr) {
  const Vec3 v = s0 + a * u + b * w;
  const double n = v.norm();
  const Vec3 s = v / n;
  const Mat3 P = (Mat3::Identity() - s * s.transpose()) / n;
  if (ds_da) *ds_da = P * u;
  if (ds_db) *ds_db = P * w;
  return s;
}

}  // namespace

std::string param_name(int j) {
  if (j >= kGeometryParams) return kFrameNames[j - kGeometryParams];
  return fmt::format(fmt::runtime(kChainNames[j % kChainParams]), j / kChainParams + 1);
}

const char* param_unit(int j) { return is_angle(j) ? "rad" : "m"; }
double param_scale(int) { return 1e-3; }

ErrorModel::ErrorModel(const Robot& r, const Geometry& g, const RigidFrame& f) : robot(r), nominal(g), frame0(f) {
  for (std::size_t i = 0; i < 3; ++i) {
    const Vec3& s = g.s[i];
    // u horizontal (⊥ s and z); w = s × u completes the tangent plane.
    Vec3 h = Vec3::UnitZ().cross(s);
    if (h.norm() < 1e-6) h = Vec3::UnitX().cross(s);
    u[i] = h.normalized();
    w[i] = s.cross(u[i]).normalized();
  }
}

Geometry ErrorModel::geometry(const Eigen::VectorXd& th) const {
  Geometry g = nominal;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const int o = kChainParams * i;
    g.f0[k] += th.segment<3>(o + F0);
    g.s[k] = direction(nominal.s[k], u[k], w[k], th[o + SA], th[o + SB]);
    g.b[k] += th.segment<3>(o + B);
    g.l[i] += th[o + L];
    g.home[i] += th[o + HOME];
  }
  return g;
}

RigidFrame ErrorModel::frame(const Eigen::VectorXd& th) const {
  if (th.size() < kParams) return frame0;
  RigidFrame f;
  f.R = exp_so3(th.segment<3>(kFrameR)) * frame0.R;
  f.t = frame0.t + th.segment<3>(kFrameT);
  return f;
}

bool platform_jacobian(const ErrorModel& model, const Geometry& g, const Vec3& rho, Vec3& P,
                       Eigen::Matrix<double, 3, kGeometryParams>& J) {
  const Robot r = with_geometry(model.robot, g);
  Data data;
  const Vec3 D = rho + g.home;
  const Status st = forward_kinematics(r, data, D);
  if (st != Status::Ok && st != Status::OutOfTravel) return false;
  P = data.P;
  // Closure |v_i| = l_i, v_i = P + b_i − f0_i − D_i s_i: v_i·dP = l_i dl_i + v_i·(df0_i − db_i + dD_i s_i + D_i ds_i).
  Mat3 V;
  for (int i = 0; i < 3; ++i) V.row(i) = (g.l[i] * data.e[static_cast<std::size_t>(i)]).transpose();
  const Eigen::PartialPivLU<Mat3> lu(V);
  if (!(std::abs(V.determinant()) > 1e-12)) return false;
  const Mat3 Vinv = lu.inverse();
  J.setZero();
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Vec3 gi = Vinv.col(i);
    const Vec3 v = V.row(i).transpose();
    const int o = kChainParams * i;
    // ∂s/∂a, ∂s/∂b at the current a, b (recovered from s and the nominal tangents).
    const double n0 = 1.0 / g.s[k].dot(model.nominal.s[k]);
    const double a = g.s[k].dot(model.u[k]) * n0, b = g.s[k].dot(model.w[k]) * n0;
    Vec3 ds_da, ds_db;
    direction(model.nominal.s[k], model.u[k], model.w[k], a, b, &ds_da, &ds_db);
    for (int c = 0; c < 3; ++c) {
      J.col(o + F0 + c) = gi * v[c];
      J.col(o + B + c) = -gi * v[c];
    }
    J.col(o + SA) = gi * (D[i] * v.dot(ds_da));
    J.col(o + SB) = gi * (D[i] * v.dot(ds_db));
    J.col(o + L) = gi * g.l[i];
    J.col(o + HOME) = gi * v.dot(g.s[k]);
  }
  return true;
}

int residuals(const ErrorModel& model, const Eigen::VectorXd& theta, const std::vector<Measurement>& rows,
              Eigen::VectorXd& r, Eigen::MatrixXd* J) {
  const bool with_frame = theta.size() >= kParams;
  const Geometry g = model.geometry(theta);
  const RigidFrame f = model.frame(theta);
  const Mat3 Jl = with_frame ? left_jacobian_so3(theta.segment<3>(kFrameR)) : Mat3::Identity();
  r.resize(3 * static_cast<Eigen::Index>(rows.size()));
  if (J) J->setZero(r.size(), theta.size());
  Eigen::Matrix<double, 3, kGeometryParams> Jp;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto row = static_cast<Eigen::Index>(3 * k);
    Vec3 P;
    if (!platform_jacobian(model, g, rows[k].rho, P, Jp)) return static_cast<int>(k);
    const Vec3 Rm = f.R * rows[k].m;
    r.segment<3>(row) = P - (Rm + f.t);
    if (!J) continue;
    J->block<3, kGeometryParams>(row, 0) = Jp;
    if (with_frame) {
      J->block<3, 3>(row, kFrameT) = -Mat3::Identity();
      J->block<3, 3>(row, kFrameR) = skew(Rm) * Jl;  // ∂(−exp(ω) R₀ m)/∂ω
    }
  }
  return -1;
}

}  // namespace lindelta::calibrate
