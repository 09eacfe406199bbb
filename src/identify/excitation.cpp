#include "lindelta/identify/excitation.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "lindelta/control/motion_check.hpp"
#include "lindelta/identify/error.hpp"
#include "lindelta/identify/identify.hpp"
#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/model/regressor.hpp"

namespace lindelta::identify {
namespace {

constexpr int kSamplesPerPeriod = 48;

struct Problem {
  const Robot& robot;
  const MotionLimits& limits;
  Vec3 tau_max;
  const ExcitationOptions& opt;
  DynParams scale;
  int harmonics;

  int dims() const { return 3 + 6 * (harmonics - 1); }

  FourierTrajectory trajectory(const Eigen::VectorXd& x) const {
    FourierTrajectory f;
    f.period = opt.period;
    f.harmonics = harmonics;
    f.centre = Vec3(x[0], x[1], x[2]);
    for (int k = 2; k <= harmonics; ++k) {
      const int o = 3 + 6 * (k - 2);
      f.a[static_cast<std::size_t>(k - 1)] = Vec3(x[o], x[o + 1], x[o + 2]);
      f.b[static_cast<std::size_t>(k - 1)] = Vec3(x[o + 3], x[o + 4], x[o + 5]);
    }
    with_rest_start(f);
    const double periods = std::max(1.0, std::ceil(opt.duration / opt.period - 1e-9));
    f.T = periods * opt.period;
    return f;
  }

  // log(condition) + penalty for every limit exceeded over one period.
  double cost(const Eigen::VectorXd& x, double* condition = nullptr) const {
    const FourierTrajectory f = trajectory(x);
    Data data;
    Regressor Y;
    Eigen::MatrixXd W(3 * kSamplesPerPeriod, kNumDynParams);
    double violation = 0;
    const auto over = [&](double value, double limit) {
      if (value > limit) violation += (value - limit) / limit;
    };
    for (int k = 0; k < kSamplesPerPeriod; ++k) {
      const TrajectoryPoint pt = f.sample(opt.period * k / kSamplesPerPeriod);
      const Status st = kinematics(robot, data, pt.p, pt.v, pt.a);
      if (st == Status::NonFinite || st == Status::Unreachable || !data.Jinv.allFinite()) {
        violation += 10.0;
        W.middleRows(3 * k, 3).setZero();
        continue;
      }
      for (int i = 0; i < 3; ++i) {
        const Chain& ch = robot.chain[i];
        over(ch.d_min + opt.travel_margin - data.d[i] + 1.0, 1.0);
        over(data.d[i] - (ch.d_max - opt.travel_margin) + 1.0, 1.0);
        over(std::abs(data.d_dot[i]), opt.limit_share * limits.max_velocity);
        over(std::abs(data.d_ddot[i]), opt.limit_share * limits.max_acceleration);
      }
      over(robot.singular.min_transmission + opt.margin_extra - data.margins.min_transmission + 1.0, 1.0);
      over(robot.singular.min_det_Jx + opt.margin_extra - data.margins.det_Jx + 1.0, 1.0);
      inverse_dynamics(robot, data);
      for (int i = 0; i < 3; ++i) over(std::abs(data.tau[i]), opt.limit_share * tau_max[i]);
      regressor(robot, data, Y);
      W.middleRows(3 * k, 3) = Y * scale.asDiagonal();
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(W);
    const auto& s = svd.singularValues();
    const double cond = s[kNumDynParams - 1] > 0 ? s[0] / s[kNumDynParams - 1] : 1e12;
    if (condition) *condition = cond;
    return std::log(std::min(cond, 1e12)) + 100.0 * violation;
  }
};

}  // namespace

Excitation design_excitation(const Robot& model, const MotionLimits& limits, const Vec3& tau_max, double rate,
                             const ExcitationOptions& opt) {
  if (opt.harmonics < 2 || opt.harmonics > FourierTrajectory::kMaxHarmonics)
    throw IdentifyError(fmt::format("excitation: harmonics must be 2..{} (got {})", FourierTrajectory::kMaxHarmonics,
                                    opt.harmonics));
  if (!(opt.period > 0) || !(opt.duration > 0))
    throw IdentifyError("excitation: period and duration must be > 0");
  Problem pb{model, limits, tau_max, opt, prior_scale(model), opt.harmonics};
  // (1+1) evolution strategy with the 1/5 success rule, from a small motion about the centre.
  std::mt19937 rng(opt.seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const int n = pb.dims();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n), step = Eigen::VectorXd::Constant(n, 0.004);
  x.head(3) = opt.centre;
  step.head(3).setConstant(0.01);
  for (int j = 3; j < n; ++j) x[j] = 0.004 * g(rng);
  double fx = pb.cost(x);
  double sigma = 1.0;
  int evaluations = 1;
  for (; evaluations < opt.evaluations; ++evaluations) {
    Eigen::VectorXd y = x;
    for (int j = 0; j < n; ++j) y[j] += sigma * step[j] * g(rng);
    const double fy = pb.cost(y);
    if (fy < fx) {
      x = y;
      fx = fy;
      sigma *= 1.5;
    } else {
      sigma *= std::pow(1.5, -0.25);
    }
    sigma = std::clamp(sigma, 1e-3, 20.0);
  }
  Excitation ex;
  ex.evaluations = evaluations;
  ex.trajectory = pb.trajectory(x);
  pb.cost(x, &ex.condition);
  // The search samples a period coarsely: check every cycle of the whole run,
  // shrinking the motion about its centre until it passes.
  MotionLimits checked = limits;
  checked.max_torque = tau_max;
  for (int shrink = 0;; ++shrink) {
    const auto v = check_motion(model, ex.trajectory, rate, checked);
    if (!v) break;
    if (shrink == 40)
      throw IdentifyError(fmt::format("excitation: no trajectory within the limits was found ({}); try a longer period",
                                      v->message()));
    for (int k = 0; k < ex.trajectory.harmonics; ++k) {
      ex.trajectory.a[static_cast<std::size_t>(k)] *= 0.97;
      ex.trajectory.b[static_cast<std::size_t>(k)] *= 0.97;
    }
  }
  Eigen::VectorXd xs = x;
  xs.tail(n - 3) = Eigen::VectorXd::Zero(n - 3);
  for (int k = 2; k <= opt.harmonics; ++k) {
    const int o = 3 + 6 * (k - 2);
    xs.segment<3>(o) = ex.trajectory.a[static_cast<std::size_t>(k - 1)];
    xs.segment<3>(o + 3) = ex.trajectory.b[static_cast<std::size_t>(k - 1)];
  }
  pb.cost(xs, &ex.condition);
  return ex;
}

}  // namespace lindelta::identify
