#include "lindelta/trajectory/plan.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace lindelta {

std::string PlanError::message() const {
  if (chain >= 0) return fmt::format("t = {:.6g} s, chain {}: {}", t, chain + 1, to_string(status));
  return fmt::format("t = {:.6g} s: {}", t, to_string(status));
}

std::optional<PlanError> plan_path(const Robot& robot, const Trajectory& path, double rate,
                                   double duration, std::vector<TorqueSample>& out) {
  if (!(rate > 0) || !std::isfinite(rate)) throw std::invalid_argument(fmt::format("rate must be > 0 Hz (got {})", rate));
  if (!(duration >= 0) || !std::isfinite(duration))
    throw std::invalid_argument(fmt::format("duration must be >= 0 s (got {})", duration));
  const long n = static_cast<long>(std::floor(duration * rate + 1e-9));
  out.clear();
  out.reserve(static_cast<std::size_t>(n + 1));
  Data data;
  TorqueSample s;
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / rate;
    const Status st = evaluate(robot, data, path.sample(t), s);
    if (st != Status::Ok) return PlanError{t, data.chain, st};
    out.push_back(s);
  }
  return std::nullopt;
}

const char* const plan_csv_header =
    "t,x,y,z,d1,d2,d3,dd1,dd2,dd3,ddd1,ddd2,ddd3,tau1,tau2,tau3,"
    "tau_inertia1,tau_inertia2,tau_inertia3,tau_velocity1,tau_velocity2,tau_velocity3,"
    "tau_gravity1,tau_gravity2,tau_gravity3";

void write_plan_csv(const std::string& file, const std::vector<TorqueSample>& samples) {
  try {
    auto out = fmt::output_file(file);
    out.print("{}\n", plan_csv_header);
    const auto v = [](const Vec3& x) { return fmt::format("{:.17g},{:.17g},{:.17g}", x[0], x[1], x[2]); };
    for (const TorqueSample& s : samples) {
      out.print("{:.17g},{},{},{},{},{},{},{},{}\n", s.ref.t, v(s.ref.p), v(s.d), v(s.d_dot), v(s.d_ddot), v(s.tau),
                v(s.tau_inertia), v(s.tau_velocity), v(s.tau_gravity));
    }
    out.close();
  } catch (const std::system_error& e) {
    throw std::runtime_error(fmt::format("{}: cannot write: {}", file, e.code().message()));
  }
}

PlanSummary summarize(const std::vector<TorqueSample>& samples) {
  PlanSummary sum;
  Vec3 in = Vec3::Zero(), vel = Vec3::Zero(), grav = Vec3::Zero();
  for (const TorqueSample& s : samples) {
    sum.peak_tau = sum.peak_tau.cwiseMax(s.tau.cwiseAbs());
    in += s.tau_inertia.cwiseAbs();
    vel += s.tau_velocity.cwiseAbs();
    grav += s.tau_gravity.cwiseAbs();
  }
  const Vec3 total = (in + vel + grav).cwiseMax(1e-300);
  sum.share_inertia = in.cwiseQuotient(total);
  sum.share_velocity = vel.cwiseQuotient(total);
  sum.share_gravity = grav.cwiseQuotient(total);
  return sum;
}

std::string format_summary(const PlanSummary& s) {
  std::string text = "motor  peak|tau| [N·m]  inertia  velocity  gravity\n";
  for (int i = 0; i < 3; ++i)
    text += fmt::format("{:>5}  {:>14.4f}  {:>6.1f}%  {:>7.1f}%  {:>6.1f}%\n", i + 1, s.peak_tau[i],
                        100 * s.share_inertia[i], 100 * s.share_velocity[i], 100 * s.share_gravity[i]);
  return text;
}

}  // namespace lindelta
