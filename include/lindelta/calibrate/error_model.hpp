// The geometric error model (docs/calibration.md): every quantity calibration
// could change, as a vector θ of deviations from a nominal geometry, and the
// residuals of measured poses with their Jacobian ∂r/∂θ.
//
//   per chain i (10 each, θ[10 i ..]): f0_ix f0_iy f0_iz  s_ia s_ib  b_ix b_iy b_iz  l_i  home_i
//   the device frame (6, θ[30 ..], --frame external): t_x t_y t_z  r_x r_y r_z
//
// s_i = normalise(s_i⁰ + a u_i + b w_i) with u_i horizontal and w_i = s_i⁰ × u_i,
// so that every value of θ is a unit rail direction. The frame is
// R = exp(r) R₀, t = t₀ + δt about a linearisation point (R₀, t₀).
// The residual of a pose is r = P(ρ; θ) − (R m + t), in the base frame.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "lindelta/calibrate/frame.hpp"
#include "lindelta/calibrate/geometry.hpp"
#include "lindelta/calibrate/measurements.hpp"

namespace lindelta::calibrate {

inline constexpr int kChainParams = 10;
inline constexpr int kGeometryParams = 30;
inline constexpr int kFrameParams = 6;
inline constexpr int kParams = 36;

// Offsets within a chain's ten.
enum ChainParam : int { F0 = 0, SA = 3, SB = 4, B = 5, L = 8, HOME = 9 };
inline constexpr int kFrameT = 30, kFrameR = 33;

std::string param_name(int j);  // "f0_1x", "s_1a", "b_2z", "l_3", "home_1", "t_x", "r_z"
const char* param_unit(int j);  // "m" or "rad"
// The size compared across parameters (1 mm or 1 mrad): columns of the
// Jacobian are multiplied by it, so singular values are in millimetres of
// platform position per millimetre or milliradian of parameter.
double param_scale(int j);

struct ErrorModel {
  Robot robot;           // the nominal robot (travel, drives; its chains are replaced)
  Geometry nominal;
  std::array<Vec3, 3> u{}, w{};  // tangents of each nominal rail direction
  RigidFrame frame0;     // the frame's linearisation point

  explicit ErrorModel(const Robot& robot, const Geometry& nominal, const RigidFrame& frame0 = {});

  Geometry geometry(const Eigen::VectorXd& theta) const;
  RigidFrame frame(const Eigen::VectorXd& theta) const;
};

// Residuals of `rows` (3 each, stacked) at θ, and if J is given ∂r/∂θ
// (3 rows × 36). Returns the index of the first row whose pose does not
// exist for this geometry, or −1.
int residuals(const ErrorModel& model, const Eigen::VectorXd& theta, const std::vector<Measurement>& rows,
              Eigen::VectorXd& r, Eigen::MatrixXd* J = nullptr);

// ∂P/∂θ of the platform centre alone (3 × 30, the geometry columns) at
// readings ρ; false if the pose does not exist.
bool platform_jacobian(const ErrorModel& model, const Geometry& g, const Vec3& rho, Vec3& P,
                       Eigen::Matrix<double, 3, kGeometryParams>& J);

}  // namespace lindelta::calibrate
