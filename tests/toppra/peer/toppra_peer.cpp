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

// lindelta's rows lo ≤ α u + β x + γ ≤ hi as TOPP-RA's canonical form
// (interpolation discretisation, TOPP-RA's default and lindelta's scheme too:
// the rows of point k+1 also bound (u_k, x_k + 2Δ_k u_k)):
// F (a u + b x + c) ≤ g with F = E, g = 0: a = [α; −α], b = [β; −β],
// c = [γ − hi; lo − γ]; x ∈ [0, x_max].
class PrecomputedRows final : public toppra::LinearConstraint {
 public:
  explicit PrecomputedRows(const ScalingProblem& p)
      : LinearConstraint(2 * p.rows_per_point, 2 * p.rows_per_point, true, false, true), p_(p) {}

 private:
  // Straight from lindelta's rows into the storage TOPP-RA allocated.
  void computeParams_impl(const toppra::GeometricPath&, const toppra::Vector&, toppra::Vectors& a,
                          toppra::Vectors& b, toppra::Vectors& c, toppra::Matrices& F, toppra::Vectors& g,
                          toppra::Bounds&, toppra::Bounds& xbound) override {
    const int n = p_.rows_per_point;
    for (std::size_t k = 0; k < p_.s.size(); ++k) {
      for (int r = 0; r < n; ++r) {
        const ScalingRow& row = p_.rows[k * static_cast<std::size_t>(n) + static_cast<std::size_t>(r)];
        a[k][r] = row.alpha, a[k][r + n] = -row.alpha;
        b[k][r] = row.beta, b[k][r + n] = -row.beta;
        c[k][r] = row.gamma - row.hi, c[k][r + n] = row.lo - row.gamma;
      }
      xbound[k] << 0.0, p_.x_max[k];
    }
    F[0].setIdentity();
    g[0].setZero();
  }
  const ScalingProblem& p_;
};

// TOPP-RA's algorithm asks the path only for its interval here.
class GridOnly final : public toppra::GeometricPath {
 public:
  explicit GridOnly(double length) : toppra::GeometricPath(1), length_(length) {}
  toppra::Vector eval_single(toppra::value_type, int) const override { return toppra::Vector::Zero(1); }
  toppra::Bound pathInterval() const override {
    toppra::Bound b;
    b << 0, length_;
    return b;
  }

 private:
  double length_;
};

ToppraScaling parametrization(toppra::algorithm::TOPPRA& algo) {
  ToppraScaling out;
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
  return out;
}

}  // namespace

struct ToppraSolver::Impl {
  std::shared_ptr<GridOnly> path;
  toppra::algorithm::TOPPRA algo;
  Impl(const ScalingProblem& p)
      : path(std::make_shared<GridOnly>(p.s.back())),
        algo(toppra::LinearConstraintPtrs{std::make_shared<PrecomputedRows>(p)}, path) {
    algo.setN(static_cast<int>(p.s.size()) - 1);
    algo.setGridpoints(Eigen::Map<const toppra::Vector>(p.s.data(), static_cast<Eigen::Index>(p.s.size())));
    algo.solver(std::make_shared<toppra::solver::Seidel>());
  }
};

ToppraSolver::ToppraSolver(const ScalingProblem& problem) : impl_(new Impl(problem)) {}
ToppraSolver::~ToppraSolver() { delete impl_; }
ToppraScaling ToppraSolver::solve() {
  try {
    return parametrization(impl_->algo);
  } catch (const std::exception& e) {
    ToppraScaling out;
    out.error = e.what();
    return out;
  }
}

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
    out = parametrization(algo);
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  return out;
}

}  // namespace lindelta::test
