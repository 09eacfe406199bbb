#include "toppra_peer.hpp"

#include <cmath>
#include <memory>
#include <toppra/algorithm/toppra.hpp>
#include <toppra/constraint/joint_torque.hpp>
#include <toppra/constraint/linear_joint_acceleration.hpp>
#include <toppra/constraint/linear_joint_velocity.hpp>
#include <toppra/geometric_path.hpp>
#include <toppra/solver/seidel.hpp>

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"

namespace lindelta::test {

namespace {

// d(s) and its s-derivatives: kinematics at (P, P', P'') gives ḋ = d', d̈ = d''.
class SliderPath final : public toppra::GeometricPath {
 public:
  SliderPath(const Robot& robot, const BlendedPath& path) : toppra::GeometricPath(3), robot_(robot), path_(path) {}
  toppra::Vector eval_single(toppra::value_type s, int order) const override {
    const PathPoint pp = path_.eval(s);
    Data data;
    kinematics(robot_, data, pp.p, pp.dp, pp.ddp);
    const Vec3& v = order == 0 ? data.d : order == 1 ? data.d_dot : data.d_ddot;
    return toppra::Vector(v);
  }
  toppra::Bound pathInterval() const override {
    toppra::Bound b;
    b << 0, path_.length();
    return b;
  }

 private:
  const Robot& robot_;
  const BlendedPath& path_;
};

// τ(d, ḋ, d̈) by the Cartesian route: FK, ẋ = J⁻¹ḋ, ẍ = J⁻¹(d̈ − u), inverse dynamics.
class DeltaTorque final : public toppra::constraint::JointTorque {
 public:
  DeltaTorque(const Robot& robot, const Vec3& tau_max)
      : JointTorque(toppra::Vector(-tau_max), toppra::Vector(tau_max), toppra::Vector()), robot_(robot) {}
  void computeInverseDynamics(const toppra::Vector& q, const toppra::Vector& v, const toppra::Vector& a,
                              toppra::Vector& tau) override {
    Data js, id;
    joint_state(robot_, js, Vec3(q), Vec3(v));
    const Vec3 P_ddot = js.Jinv * (Vec3(a) - js.u);
    inverse_dynamics(robot_, id, js.P, js.P_dot, P_ddot);
    tau = id.tau;
  }

 private:
  const Robot& robot_;
};

}  // namespace

ToppraScaling toppra_scaling(const Robot& robot, const BlendedPath& path, const MotionLimits& lim,
                             const std::vector<double>& grid) {
  ToppraScaling out;
  try {
    auto gp = std::make_shared<SliderPath>(robot, path);
    const toppra::Vector v = toppra::Vector::Constant(3, lim.max_velocity);
    const toppra::Vector a = toppra::Vector::Constant(3, lim.max_acceleration);
    toppra::LinearConstraintPtrs constraints{
        std::make_shared<DeltaTorque>(robot, lim.max_torque),
        std::make_shared<toppra::constraint::LinearJointVelocity>(-v, v),
        std::make_shared<toppra::constraint::LinearJointAcceleration>(-a, a)};
    toppra::algorithm::TOPPRA algo(constraints, gp);
    algo.setN(static_cast<int>(grid.size()) - 1);
    algo.setGridpoints(Eigen::Map<const toppra::Vector>(grid.data(), static_cast<Eigen::Index>(grid.size())));
    algo.solver(std::make_shared<toppra::solver::Seidel>());
    const toppra::ReturnCode rc = algo.computePathParametrization(0, 0);
    if (rc != toppra::ReturnCode::OK) {
      out.error = "TOPP-RA return code " + std::to_string(static_cast<int>(rc));
      return out;
    }
    const toppra::ParametrizationData& pd = algo.getParameterizationData();
    out.s.assign(pd.gridpoints.data(), pd.gridpoints.data() + pd.gridpoints.size());
    out.x.assign(pd.parametrization.data(), pd.parametrization.data() + pd.parametrization.size());
    for (std::size_t k = 0; k + 1 < out.s.size(); ++k)
      out.duration += 2 * (out.s[k + 1] - out.s[k]) /
                      (std::sqrt(std::max(0.0, out.x[k])) + std::sqrt(std::max(0.0, out.x[k + 1])));
    out.ok = true;
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  return out;
}

}  // namespace lindelta::test
