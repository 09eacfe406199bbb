#include "lindelta/identify/identify.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "lindelta/identify/bounded_lsq.hpp"
#include "lindelta/identify/error.hpp"
#include "lindelta/identify/filter.hpp"

namespace lindelta::identify {
namespace {

using Idx = DynParamIndex;

struct Stack {
  Eigen::MatrixXd W;  // 3 rows per sample, all 16 columns (column 0: the platform mass incl. payload)
  Eigen::VectorXd tau, payload;  // measured torque rows; the payload of each row's run
  std::size_t samples = 0;
};

// Y of every sample of a stretch (3 rows each); IdentifyError at a state with no pose.
Eigen::MatrixXd stretch_regressor(const Robot& model, const Stretch& st, const std::string& where) {
  Eigen::MatrixXd W(static_cast<Eigen::Index>(3 * st.size()), kNumDynParams);
  Data data;
  Regressor Y;
  for (std::size_t k = 0; k < st.size(); ++k) {
    const Observation& o = st[k];
    const Status s = joint_regressor(model, data, o.d, o.d_dot, o.d_ddot, Y);
    if (s == Status::NonFinite || s == Status::Inconsistent || !Y.allFinite())
      throw IdentifyError(fmt::format("{}: t = {:.3f} s: measured slider positions ({:.4f}, {:.4f}, {:.4f}) m: {} "
                                      "(a log of another robot, or a wrong --config?)",
                                      where, o.t, o.d[0], o.d[1], o.d[2], to_string(s)));
    W.middleRows(static_cast<Eigen::Index>(3 * k), 3) = Y;
  }
  return W;
}

// Parallel filtering: every regressor column and the torque through the same
// zero-phase filter (so W θ = τ holds for the filtered signals too, friction
// steps included), the edges dropped, every stride-th sample kept.
Stack stack(const Robot& model, const std::vector<RunLog>& logs, const std::vector<double>& payloads,
            const FilterOptions& opt) {
  std::vector<Eigen::MatrixXd> Ws;
  std::vector<Eigen::VectorXd> taus;
  std::vector<double> pay;
  std::size_t rows = 0;
  for (std::size_t r = 0; r < logs.size(); ++r) {
    const IirFilter filter = butterworth_lowpass(opt.order, opt.cutoff_hz, 1.0 / logs[r].period);
    const std::size_t edge = edge_rows(opt, logs[r].period);
    for (const Stretch& st : motion_states(logs[r], opt)) {
      const Eigen::MatrixXd W = stretch_regressor(model, st, logs[r].path);
      const std::size_t n = st.size();
      std::vector<std::size_t> keep;
      const std::size_t stride = stride_rows(opt, logs[r].period);
      for (std::size_t k = edge; k + edge < n; k += stride) keep.push_back(k);
      if (keep.empty()) continue;
      Eigen::MatrixXd Wf(static_cast<Eigen::Index>(3 * keep.size()), kNumDynParams);
      Eigen::VectorXd tf(static_cast<Eigen::Index>(3 * keep.size()));
      std::vector<double> x(n);
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j <= kNumDynParams; ++j) {
          for (std::size_t k = 0; k < n; ++k)
            x[k] = j < kNumDynParams ? W(static_cast<Eigen::Index>(3 * k) + i, j) : st[k].tau[i];
          const std::vector<double> y = filtfilt(filter, x);
          for (std::size_t q = 0; q < keep.size(); ++q) {
            const Eigen::Index row = static_cast<Eigen::Index>(3 * q) + i;
            if (j < kNumDynParams)
              Wf(row, j) = y[keep[q]];
            else
              tf[row] = y[keep[q]];
          }
        }
      }
      rows += static_cast<std::size_t>(Wf.rows());
      Ws.push_back(std::move(Wf));
      taus.push_back(std::move(tf));
      pay.push_back(payloads[r]);
    }
  }
  Stack s;
  s.samples = rows / 3;
  s.W.resize(static_cast<Eigen::Index>(rows), kNumDynParams);
  s.tau.resize(static_cast<Eigen::Index>(rows));
  s.payload.resize(static_cast<Eigen::Index>(rows));
  Eigen::Index row = 0;
  for (std::size_t b = 0; b < Ws.size(); ++b) {
    s.W.middleRows(row, Ws[b].rows()) = Ws[b];
    s.tau.segment(row, Ws[b].rows()) = taus[b];
    s.payload.segment(row, Ws[b].rows()).setConstant(pay[b]);
    row += Ws[b].rows();
  }
  return s;
}

std::string param_list(const std::vector<int>& idx, const std::vector<std::string>& names) {
  std::vector<std::string> s;
  for (int j : idx) s.push_back(names[static_cast<std::size_t>(j)]);
  return fmt::format("{}", fmt::join(s, ", "));
}

Vec3 rms_per_motor(const Eigen::VectorXd& e) {
  Vec3 s = Vec3::Zero();
  const Eigen::Index n = e.size() / 3;
  for (Eigen::Index k = 0; k < n; ++k)
    for (int i = 0; i < 3; ++i) s[i] += e[3 * k + i] * e[3 * k + i];
  return n > 0 ? Vec3((s / static_cast<double>(n)).cwiseSqrt()) : s;
}

}  // namespace

DynParams prior_scale(const Robot& model) noexcept {
  DynParams s = dyn_params(model);
  s[Idx::platform] = model.m_p;
  for (int j = 0; j < kNumDynParams; ++j) {
    const double typical = j < Idx::rotor ? 0.05 : j < Idx::coulomb ? 1e-5 : j < Idx::viscous ? 0.02 : 2e-4;
    if (!(s[j] > typical)) s[j] = std::max(s[j] > 0 ? s[j] : 0.0, typical);
  }
  return s;
}

std::vector<std::string> estimate_names() {
  std::vector<std::string> n{"m_p"};
  for (int j = 1; j < kNumDynParams; ++j) n.emplace_back(dyn_param_name(j));
  return n;
}

BaseParameters excitation_of(const Robot& model, const std::vector<Observation>& samples, double tolerance) {
  return base_parameters(stretch_regressor(model, samples, "trajectory"), prior_scale(model), tolerance);
}

namespace {

// The unknowns: all 16 (θ_0 = m_p, each run's payload known), or the payload alone;
// the columns of the regressor they multiply, the torque left to explain, their scales and lower bounds.
struct Unknowns {
  Eigen::MatrixXd A;
  Eigen::VectorXd y, scale, lower;
  std::vector<int> index;
};

Unknowns unknowns(const Robot& model, const Stack& s, const IdentifyOptions& opt, const DynParams& theta_model) {
  Unknowns u;
  if (opt.payload_only) {
    u.A = s.W.col(Idx::platform);
    u.y = s.tau - s.W * theta_model;  // everything but the payload, from the model
    u.scale = Eigen::VectorXd::Constant(1, std::max(model.m_load, 0.05));
    u.lower = Eigen::VectorXd::Zero(1);
    u.index = {Idx::platform};
    return u;
  }
  u.A = s.W;
  u.y = s.tau - s.W.col(Idx::platform).cwiseProduct(s.payload);
  u.scale = prior_scale(model);
  u.lower.resize(kNumDynParams);
  for (int j = 0; j < kNumDynParams; ++j) u.lower[j] = j < Idx::coulomb ? 1e-6 * u.scale[j] : 0.0;
  for (int j = 0; j < kNumDynParams; ++j) u.index.push_back(j);
  return u;
}

// Variances of the parameters not at a bound: the diagonal of s² (A_fᵀ A_f)⁻¹,
// s² the weighted residual variance; zero for those at a bound.
Eigen::VectorXd free_variances(const Eigen::MatrixXd& Aw, const Eigen::VectorXd& yw, const BoundedLsq& fit) {
  const Eigen::Index n = Aw.cols();
  std::vector<Eigen::Index> free;
  for (Eigen::Index j = 0; j < n; ++j)
    if (!fit.at_bound[static_cast<std::size_t>(j)]) free.push_back(j);
  Eigen::VectorXd var = Eigen::VectorXd::Zero(n);
  if (free.empty()) return var;
  Eigen::MatrixXd Af(Aw.rows(), static_cast<Eigen::Index>(free.size()));
  for (std::size_t k = 0; k < free.size(); ++k) Af.col(static_cast<Eigen::Index>(k)) = Aw.col(free[k]);
  const double s2 = (yw - Aw * fit.x).squaredNorm() / static_cast<double>(static_cast<std::size_t>(Aw.rows()) - free.size());
  const Eigen::MatrixXd cov = s2 * (Af.transpose() * Af).inverse();
  for (std::size_t k = 0; k < free.size(); ++k) var[free[k]] = cov(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k));
  return var;
}

// Every unknown excited on its own, or an error naming those that are not and what they are seen only as.
void check_rank(const BaseParameters& base, int n, const std::vector<std::string>& fit_names, std::size_t runs) {
  if (base.rank >= n) return;
  std::string combos;
  for (const BaseCombination& c : base.combinations) combos += "; " + format_combination(c, fit_names);
  throw IdentifyError(fmt::format(
      "regressor rank {} of {}: the run{} {} not excite {} separately{} (identifiable only as{}); record a run "
      "of --trajectory excitation",
      base.rank, n, runs > 1 ? "s" : "", runs > 1 ? "do" : "does", param_list(base.not_alone, fit_names),
      base.rank == 0 ? " (no motion)" : "", combos.empty() ? " nothing" : combos.substr(1)));
}

}  // namespace

Identification fit(const Robot& model, const std::vector<RunLog>& logs, const IdentifyOptions& opt) {
  if (logs.empty()) throw IdentifyError("no run logs given");
  Identification id;
  for (const RunLog& log : logs)
    id.run_payloads.push_back(opt.payload ? *opt.payload : log.payload ? *log.payload : model.m_load);
  const Stack s = stack(model, logs, id.run_payloads, opt.filter);
  id.samples = s.samples;
  const std::vector<std::string> names = estimate_names();

  DynParams theta_model = dyn_params(model);
  theta_model[Idx::platform] = model.m_p;
  const Unknowns u = unknowns(model, s, opt, theta_model);
  const Eigen::MatrixXd& A = u.A;
  const Eigen::VectorXd &y = u.y, &scale = u.scale, &lower = u.lower;
  const std::vector<int>& index = u.index;
  const int n = static_cast<int>(A.cols());
  const std::size_t rows = static_cast<std::size_t>(A.rows());
  if (rows < static_cast<std::size_t>(5 * n))
    throw IdentifyError(fmt::format("too few samples: {} filtered samples ({} rows) for {} parameters (at least {} rows)",
                                    s.samples, rows, n, 5 * n));

  std::vector<std::string> fit_names;
  for (int j : index) fit_names.push_back(opt.payload_only ? "payload" : names[static_cast<std::size_t>(j)]);
  id.base = base_parameters(A, scale, opt.tolerance);
  check_rank(id.base, n, fit_names, logs.size());

  // Unweighted fit in scaled units, for the per-motor noise levels.
  const Eigen::MatrixXd As = A * scale.asDiagonal();
  const Eigen::VectorXd x0 = As.colPivHouseholderQr().solve(y);
  const Vec3 sigma0 = rms_per_motor(y - As * x0);
  const double dof_factor = std::sqrt(static_cast<double>(rows) / static_cast<double>(rows - static_cast<std::size_t>(n)));
  for (int i = 0; i < 3; ++i) id.sigma[i] = std::max(sigma0[i] * dof_factor, 1e-9);

  // Weighted, bounded fit.
  Eigen::VectorXd w(static_cast<Eigen::Index>(rows));
  for (Eigen::Index r = 0; r < w.size(); ++r) w[r] = 1.0 / id.sigma[static_cast<int>(r % 3)];
  const Eigen::MatrixXd Aw = w.asDiagonal() * As;
  const Eigen::VectorXd yw = w.cwiseProduct(y);
  const BoundedLsq fit = lower_bounded_lsq(Aw, yw, lower.cwiseQuotient(scale));
  if (!fit.converged) throw IdentifyError("bounded least squares did not converge");
  const Eigen::VectorXd x = fit.x;

  const Eigen::VectorXd var = free_variances(Aw, yw, fit);

  DynParams theta = theta_model;
  for (int k = 0; k < n; ++k) {
    const int j = index[static_cast<std::size_t>(k)];
    Estimate e;
    e.index = j;
    e.name = fit_names[static_cast<std::size_t>(k)];
    e.unit = std::string(dyn_param_unit(j));
    e.prior = opt.payload_only ? model.m_load : theta_model[j];
    e.value = x[k] * scale[k];
    e.stddev = std::sqrt(var[k]) * scale[k];
    e.rel_stddev = e.value != 0 ? e.stddev / std::abs(e.value) : std::numeric_limits<double>::infinity();
    e.at_bound = fit.at_bound[static_cast<std::size_t>(k)];
    id.estimates.push_back(e);
    if (!opt.payload_only) theta[j] = e.value;
  }
  id.robot = model;
  if (opt.payload_only) {
    id.robot.m_load = id.estimates[0].value;
  } else {
    theta[Idx::platform] += model.m_load;  // set_dyn_params takes the platform with the model's payload
    set_dyn_params(id.robot, theta);
  }
  // Filtered measured − predicted torque, before and after.
  const Eigen::VectorXd y_model = opt.payload_only ? Eigen::VectorXd(y - A * model.m_load) : Eigen::VectorXd(y - A * theta_model);
  id.rms_model = rms_per_motor(y_model);
  id.rms_identified = rms_per_motor(y - As * x);
  return id;
}

}  // namespace lindelta::identify
