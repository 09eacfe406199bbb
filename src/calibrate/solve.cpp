#include "solve.hpp"

#include <unsupported/Eigen/LevenbergMarquardt>

namespace lindelta::calibrate::detail {
namespace {

// A step to where a pose does not exist costs as if every coordinate were 1 m
// off, so the solver rejects it and shrinks its trust region.
constexpr double kNoPose = 1.0;

struct Functor : Eigen::DenseFunctor<double> {
  Functor(const ErrorModel& m, const std::vector<Measurement>& r, const Eigen::MatrixXd& b)
      : Eigen::DenseFunctor<double>(static_cast<int>(b.cols()), static_cast<int>(3 * r.size())), model(m), rows(r), B(b) {}

  int operator()(const Eigen::VectorXd& z, Eigen::VectorXd& f) const {
    if (residuals(model, B * z, rows, f) >= 0) f.setConstant(3 * static_cast<Eigen::Index>(rows.size()), kNoPose);
    return 0;
  }
  int df(const Eigen::VectorXd& z, Eigen::MatrixXd& J) const {
    Eigen::VectorXd f;
    Eigen::MatrixXd Jt;
    if (residuals(model, B * z, rows, f, &Jt) >= 0) Jt.setZero(3 * static_cast<Eigen::Index>(rows.size()), B.rows());
    J = Jt * B;
    return 0;
  }

  const ErrorModel& model;
  const std::vector<Measurement>& rows;
  const Eigen::MatrixXd& B;
};

const char* words(Eigen::LevenbergMarquardtSpace::Status s) {
  using namespace Eigen::LevenbergMarquardtSpace;
  switch (s) {
    case RelativeReductionTooSmall: return "converged (relative reduction of the residual below ftol)";
    case RelativeErrorTooSmall: return "converged (relative change of the parameters below xtol)";
    case RelativeErrorAndReductionTooSmall: return "converged (residual and parameters both settled)";
    case CosinusTooSmall: return "converged (residual orthogonal to the Jacobian's columns)";
    case TooManyFunctionEvaluation: return "stopped: too many evaluations";
    case FtolTooSmall: return "stopped: ftol too small, no further reduction possible";
    case XtolTooSmall: return "stopped: xtol too small, no further improvement possible";
    case GtolTooSmall: return "converged (gradient orthogonal to the residual)";
    case ImproperInputParameters: return "refused: improper input parameters";
    default: return "stopped";
  }
}

}  // namespace

Solution least_squares(const ErrorModel& model, const std::vector<Measurement>& rows, const Eigen::MatrixXd& B) {
  Functor f(model, rows, B);
  Eigen::LevenbergMarquardt<Functor> lm(f);
  lm.setXtol(1e-12);
  lm.setFtol(1e-14);
  lm.setGtol(0);
  lm.setMaxfev(2000);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(B.cols());
  namespace lms = Eigen::LevenbergMarquardtSpace;
  const lms::Status st = B.cols() > 0 ? lm.minimize(z) : lms::RelativeErrorTooSmall;
  Solution s;
  s.z = z;
  s.theta = B * z;
  s.iterations = static_cast<int>(lm.iterations());
  s.evaluations = static_cast<int>(lm.nfev());
  s.status = words(st);
  // FtolTooSmall/XtolTooSmall: at machine precision, e.g. exact measurements.
  s.converged = st == lms::RelativeReductionTooSmall || st == lms::RelativeErrorTooSmall ||
                st == lms::RelativeErrorAndReductionTooSmall || st == lms::CosinusTooSmall || st == lms::GtolTooSmall ||
                st == lms::FtolTooSmall || st == lms::XtolTooSmall;
  return s;
}

Eigen::MatrixXd fit_jacobian(const ErrorModel& model, const std::vector<Measurement>& rows, const Eigen::MatrixXd& B,
                             const Eigen::VectorXd& z) {
  Eigen::VectorXd f;
  Eigen::MatrixXd J;
  residuals(model, B * z, rows, f, &J);
  return J * B;
}

}  // namespace lindelta::calibrate::detail
