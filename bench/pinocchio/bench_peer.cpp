// The peer benchmark (issue 6): the same per-sample job — platform P, Ṗ, P̈ in,
// three motor torques out — done by lindelta, by the paper's link-Jacobian
// form with dynamic-size Eigen (naive, tests/support), and by Pinocchio's C++ API on a tree-plus-closures
// model of the robot (forward kinematics, closure Jacobian, constrained q̇ and
// q̈, RNEA, a fixed 12×12 solve; everything preallocated).
// bench/table.py runs it and prints the table (min / median / max, ratios):
//   bench/table.py build/bench/pinocchio/bench_peer --repetitions 10 --ratio-to Lindelta
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/robot.hpp"
#include "lindelta/trajectory/paper_trajectory.hpp"
#include "support/naive_dynamics.hpp"
#include "pinocchio_delta.hpp"

namespace {
using namespace lindelta;

// 200 samples of the paper's spiral: every call sees a different state.
struct Samples {
  std::vector<TrajectoryPoint> pts;
  std::vector<Eigen::VectorXd> p, v, a;  // the same, for the naive route
  Samples() {
    const SpiralPath path = *paper_trajectory("spiral");
    for (int k = 0; k < 200; ++k) {
      pts.push_back(sample(path, path.duration() * k / 199.0));
      p.emplace_back(pts.back().p), v.emplace_back(pts.back().v), a.emplace_back(pts.back().a);
    }
  }
};
const Samples& samples() {
  static const Samples s;
  return s;
}

// All three routes give the same torques on every sample, or the run is void.
bool routes_agree() {
  static const bool ok = [] {
    const Robot robot = reference_robot();
    const naive::NaiveRobot nr = naive::to_naive(robot);
    oracle::PinocchioDelta pin(robot), pin_compact(robot, oracle::Joints::Compact);
    Data data;
    double worst = 0;
    for (std::size_t k = 0; k < samples().pts.size(); ++k) {
      const TrajectoryPoint& s = samples().pts[k];
      Vec3 tau_pin, tau_compact;
      if (inverse_dynamics(robot, data, s.p, s.v, s.a) != Status::Ok ||
          !pin.inverse_dynamics(s.p, s.v, s.a, tau_pin) || !pin_compact.inverse_dynamics(s.p, s.v, s.a, tau_compact))
        return false;
      const Eigen::VectorXd tau_naive = naive::inverse_dynamics(nr, samples().p[k], samples().v[k], samples().a[k]);
      const double scale = data.tau.cwiseAbs().maxCoeff();
      worst = std::max({worst, (tau_pin - data.tau).cwiseAbs().maxCoeff() / scale,
                        (tau_compact - data.tau).cwiseAbs().maxCoeff() / scale,
                        (Vec3(tau_naive) - data.tau).cwiseAbs().maxCoeff() / scale});
    }
    std::fprintf(stderr, "bench_peer: lindelta, naive and Pinocchio torques agree on %zu spiral samples "
                 "(max rel diff %.1e)\n", samples().pts.size(), worst);
    return worst < 1e-9;
  }();
  return ok;
}

void BM_Lindelta_InverseDynamics(benchmark::State& state) {
  if (!routes_agree()) return state.SkipWithError("routes disagree");
  const Robot robot = reference_robot();
  Data data;
  const auto& pts = samples().pts;
  std::size_t k = 0;
  for (auto _ : state) {
    const TrajectoryPoint& s = pts[k];
    benchmark::DoNotOptimize(inverse_dynamics(robot, data, s.p, s.v, s.a));
    benchmark::DoNotOptimize(data.tau);
    if (++k == pts.size()) k = 0;
  }
}
BENCHMARK(BM_Lindelta_InverseDynamics);

void BM_Naive_DynamicSizeEigen(benchmark::State& state) {
  if (!routes_agree()) return state.SkipWithError("routes disagree");
  const naive::NaiveRobot nr = naive::to_naive(reference_robot());
  const Samples& s = samples();
  std::size_t k = 0;
  for (auto _ : state) {
    Eigen::VectorXd tau = naive::inverse_dynamics(nr, s.p[k], s.v[k], s.a[k]);
    benchmark::DoNotOptimize(tau.data());
    if (++k == s.p.size()) k = 0;
  }
}
BENCHMARK(BM_Naive_DynamicSizeEigen);

void BM_Pinocchio_ClosedChainRNEA(benchmark::State& state, oracle::Joints joints) {
  if (!routes_agree()) return state.SkipWithError("routes disagree");
  oracle::PinocchioDelta pin(reference_robot(), joints);
  const auto& pts = samples().pts;
  Vec3 tau;
  std::size_t k = 0;
  for (auto _ : state) {
    const TrajectoryPoint& s = pts[k];
    benchmark::DoNotOptimize(pin.inverse_dynamics(s.p, s.v, s.a, tau));
    benchmark::DoNotOptimize(tau);
    if (++k == pts.size()) k = 0;
  }
}
BENCHMARK_CAPTURE(BM_Pinocchio_ClosedChainRNEA, ElementaryJoints, oracle::Joints::Elementary);
BENCHMARK_CAPTURE(BM_Pinocchio_ClosedChainRNEA, CompactJoints, oracle::Joints::Compact);

}  // namespace

BENCHMARK_MAIN();
