// Per-call cost of the model functions, and of one control cycle's model work.
#include <benchmark/benchmark.h>

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/trajectory/paper_trajectory.hpp"

namespace {
using namespace lindelta;

struct Fixture {
  Robot robot = reference_robot();
  SpiralPath path = *paper_trajectory("load-x");
  std::vector<TrajectoryPoint> pts;
  Fixture() {
    robot.m_load = *path.payload();
    for (int k = 0; k <= 2000; ++k) pts.push_back(sample(path, k * 1e-3));
  }
  const TrajectoryPoint& at(std::size_t k) const { return pts[k % pts.size()]; }
};
const Fixture& fx() {
  static const Fixture f;
  return f;
}

void BM_InverseKinematics(benchmark::State& state) {
  const auto& f = fx();
  Data data;
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(inverse_kinematics(f.robot, data, f.at(k++).p));
    benchmark::DoNotOptimize(data.d);
  }
}
BENCHMARK(BM_InverseKinematics);

void BM_ForwardKinematics(benchmark::State& state) {
  const auto& f = fx();
  Data data;
  std::vector<Vec3> ds;
  for (const auto& p : f.pts) {
    inverse_kinematics(f.robot, data, p.p);
    ds.push_back(data.d);
  }
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(forward_kinematics(f.robot, data, ds[k++ % ds.size()]));
    benchmark::DoNotOptimize(data.P);
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_Jacobian(benchmark::State& state) {
  const auto& f = fx();
  Data data;
  inverse_kinematics(f.robot, data, f.at(0).p);
  for (auto _ : state) {
    benchmark::DoNotOptimize(jacobian(f.robot, data));
    benchmark::DoNotOptimize(data.Jinv);
  }
}
BENCHMARK(BM_Jacobian);

// Given P, Ṗ, P̈: IK, J, ḋ and d̈ (what inverse dynamics starts from).
void BM_Kinematics(benchmark::State& state) {
  const auto& f = fx();
  Data data;
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& pt = f.at(k++);
    benchmark::DoNotOptimize(kinematics(f.robot, data, pt.p, pt.v, pt.a));
    benchmark::DoNotOptimize(data.d_ddot);
  }
}
BENCHMARK(BM_Kinematics);

// Given P, Ṗ, P̈: kinematics and the motor torques (the Cartesian route).
void BM_InverseDynamics(benchmark::State& state) {
  const auto& f = fx();
  Data data;
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& pt = f.at(k++);
    benchmark::DoNotOptimize(inverse_dynamics(f.robot, data, pt.p, pt.v, pt.a));
    benchmark::DoNotOptimize(data.tau);
  }
}
BENCHMARK(BM_InverseDynamics);

// M(d), c(d, ḋ), G(d) at a state whose kinematics is already known.
void BM_MassVelocityGravity(benchmark::State& state) {
  const auto& f = fx();
  Data data;
  kinematics(f.robot, data, f.at(300).p, f.at(300).v, f.at(300).a);
  for (auto _ : state) {
    joint_terms(f.robot, data);
    benchmark::DoNotOptimize(data.M);
    benchmark::DoNotOptimize(data.c);
    benchmark::DoNotOptimize(data.G);
  }
}
BENCHMARK(BM_MassVelocityGravity);

// One control cycle's model work: IK + J of the reference with τ_ff, FK of the
// measured state with J, and M, c, G there (what the CST law needs).
void BM_ControlCycleModel(benchmark::State& state) {
  const auto& f = fx();
  Data ref, meas;
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& pt = f.at(k++);
    benchmark::DoNotOptimize(inverse_dynamics(f.robot, ref, pt.p, pt.v, pt.a));
    benchmark::DoNotOptimize(joint_state(f.robot, meas, ref.d, ref.d_dot));
    joint_terms(f.robot, meas);
    benchmark::DoNotOptimize(meas.M);
    benchmark::DoNotOptimize(meas.c);
    benchmark::DoNotOptimize(meas.G);
  }
}
BENCHMARK(BM_ControlCycleModel);

}  // namespace
