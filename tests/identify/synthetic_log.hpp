// A run log made from the model of a "true" machine without the simulated
// drives: positions of the trajectory quantised to encoder counts, torques the
// machine's mean over each period (Simpson) plus Gaussian sensor noise. The
// timing is the record's (identify/observations.hpp).
#pragma once
#include <cmath>
#include <random>

#include "lindelta/identify/run_log.hpp"
#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/trajectory/trajectory.hpp"

namespace lindelta::test {

inline identify::RunLog synthetic_log(const Robot& machine, const Trajectory& path, double noise, unsigned seed,
                                      double rate = 1000.0, double counts_per_metre = 1048576.0 / (2 * M_PI * 0.031)) {
  identify::RunLog log;
  log.path = "synthetic.csv";
  log.period = 1.0 / rate;
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, noise);
  Data data;
  const auto tau_at = [&](double t) {
    const TrajectoryPoint pt = path.sample(t);
    kinematics(machine, data, pt.p, pt.v, pt.a);
    inverse_dynamics(machine, data);
    return Vec3(data.tau);
  };
  const long n = static_cast<long>(std::floor(path.duration() * rate));
  for (long k = 1; k <= n; ++k) {
    const double t = static_cast<double>(k) / rate, T = 1.0 / rate;
    identify::LogRow r;
    r.cycle = static_cast<std::uint64_t>(k);
    r.t = t;
    r.motion = true;
    const Vec3 tau = (tau_at(t - T) + 4.0 * tau_at(t - 0.5 * T) + tau_at(t)) / 6.0;
    const TrajectoryPoint pt = path.sample(t);
    inverse_kinematics(machine, data, pt.p);
    for (int i = 0; i < 3; ++i) {
      r.d[i] = std::round(data.d[i] * counts_per_metre) / counts_per_metre;
      r.tau[i] = tau[i] + (noise > 0 ? g(rng) : 0.0);
    }
    log.rows.push_back(r);
  }
  return log;
}

// The reference robot with every mass off by up to ±20 %, other rotor
// inertias and belt friction: the machine a model is identified against.
inline Robot hidden_machine(const Robot& model) {
  Robot m = model;
  m.m_p *= 1.17;
  const double ks[3] = {0.85, 1.12, 1.2}, kl[3] = {1.2, 0.82, 1.1}, kj[3] = {1.15, 0.9, 1.05};
  for (int i = 0; i < 3; ++i) {
    m.chain[i].m_s *= ks[i];
    m.chain[i].m_l *= kl[i];
    m.drive[i].J_m *= kj[i];
    m.drive[i].F_c = 0.03 + 0.01 * i;
    m.drive[i].F_v = 2e-4 + 1e-4 * i;
  }
  return m;
}

}  // namespace lindelta::test
