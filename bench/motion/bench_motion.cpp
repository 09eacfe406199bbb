// The standard pick-and-place cycle (25 mm up, 305 mm across, 25 mm down and
// back, corners blended 12.5 mm, 0.1 kg, the reference robot, the shipped
// limits: 1.91 N·m, 1 m/s, 30 m/s² per slider):
//  - planning time of one cycle: lindelta's time-optimal (closed-form
//    reachability) and jerk-limited (Ruckig) plans, each with the exact-model
//    check at every 1 kHz sample; the bare time-optimal scaling (end to end:
//    grid, constraint rows from the model, solver); TOPP-RA's solver on the
//    same rows (end to end, and solver only beside lindelta's solver only);
//    TOPP-RA through its own interfaces (JointTorque), as its users call it;
//  - counters: the cycle's duration and cycles per minute (time-optimal,
//    jerk-limited, TOPP-RA, and the kinematic planner below);
//  - a job of N cycles as `lindelta_ctrl run --pick-place --cycles N` plans it
//    before moving (the cycle planned once and repeated, then the motion
//    check): the time must not grow with N.
#include <benchmark/benchmark.h>

#include <memory>

#include "lindelta/control/motion_check.hpp"
#include "lindelta/trajectory/kinematic_limits.hpp"
#include "lindelta/trajectory/moves.hpp"
#include "lindelta/trajectory/repeated_cycle.hpp"
#include "toppra_peer.hpp"

namespace {

using namespace lindelta;

const Vec3 kPick(-0.1525, 0, -0.98), kPlace(0.1525, 0, -0.98);
constexpr double kLift = 0.025, kBlend = 0.0125, kPayload = 0.1;

Robot loaded() {
  Robot r = reference_robot();
  r.m_load = kPayload;
  return r;
}

std::vector<Move> cycle_moves() {
  PickPlace pp;
  pp.pick = kPick;
  pp.place = kPlace;
  pp.lift = kLift;
  pp.blend = kBlend;
  return pick_place_moves(pp);
}

// The cycle's two rest-to-rest paths, as plan_moves builds them.
std::vector<std::shared_ptr<const BlendedPath>> halves() {
  const Vec3 up(0, 0, kLift);
  return {std::make_shared<const BlendedPath>(std::vector<Vec3>{kPick, kPick + up, kPlace + up, kPlace},
                                              std::vector<double>{0, kBlend, kBlend, 0}),
          std::make_shared<const BlendedPath>(std::vector<Vec3>{kPlace, kPlace + up, kPick + up, kPick},
                                              std::vector<double>{0, kBlend, kBlend, 0})};
}

void counters(benchmark::State& state, double cycle) {
  state.counters["cycle_s"] = cycle;
  state.counters["cycles_per_min"] = 60.0 / cycle;
}

void plan_cycle(benchmark::State& state, Profile profile) {
  const Robot robot = loaded();
  const std::vector<Move> moves = cycle_moves();
  MovePlanOptions opt;
  opt.profile = profile;
  double T = 0;
  for (auto _ : state) {
    const MovePlan plan = plan_moves(robot, kPick, moves, opt);
    T = plan.duration();
    benchmark::DoNotOptimize(&T);  // by address: the register form corrupts a double here (benchmark 1.7, GCC 12)
  }
  counters(state, T);
}

void BM_PickPlaceCycle_TimeOptimal(benchmark::State& state) { plan_cycle(state, Profile::TimeOptimal); }
void BM_PickPlaceCycle_JerkLimited(benchmark::State& state) { plan_cycle(state, Profile::JerkLimited); }

// A job of range(0) cycles from elsewhere (to the pick point first), planned
// and checked as a run does before it moves.
void BM_PickPlaceJob(benchmark::State& state) {
  const Robot robot = loaded();
  PickPlace pp;
  pp.pick = kPick;
  pp.place = kPlace;
  pp.lift = kLift;
  pp.blend = kBlend;
  pp.cycles = static_cast<int>(state.range(0));
  const MovePlanOptions opt;
  double T = 0;
  for (auto _ : state) {
    const auto job = std::make_shared<const RepeatedCycle>(plan_pick_place(robot, Vec3(0, 0, -0.9), pp, opt));
    const Motion m = plan_motion(robot, Vec3(0, 0, -0.9), job, -1, opt.check_rate, opt.limits);
    T = m.duration();
    benchmark::DoNotOptimize(&T);
  }
  state.counters["job_s"] = T;
}

// The scaling alone (grid, constraints from the model, both passes): what TOPP-RA does.
void BM_PickPlaceCycle_TimeOptimalScalingOnly(benchmark::State& state) {
  const Robot robot = loaded();
  const auto paths = halves();
  const MotionLimits lim;
  double T = 0;
  for (auto _ : state) {
    T = 0;
    for (const auto& p : paths) T += solve_time_optimal(torque_problem(robot, *p, lim, default_grid(*p))).duration();
    benchmark::DoNotOptimize(&T);  // by address: the register form corrupts a double here (benchmark 1.7, GCC 12)
  }
  counters(state, T);
}

// Solver only, both solvers on the same precomputed constraint data (torque_problem()
// of both halves, computed once outside the timing): lindelta's closed-form passes
// against TOPP-RA's TOPPRA + Seidel (which also copies the rows into the storage it allocates).
void BM_Solver_Lindelta(benchmark::State& state) {
  const Robot robot = loaded();
  std::vector<ScalingProblem> problems;
  for (const auto& p : halves()) problems.push_back(torque_problem(robot, *p, MotionLimits{}, default_grid(*p)));
  double T = 0;
  for (auto _ : state) {
    T = 0;
    for (const ScalingProblem& pr : problems) T += solve_time_optimal(pr).duration();
    benchmark::DoNotOptimize(&T);
  }
  counters(state, T);
}

void BM_Solver_Toppra(benchmark::State& state) {
  const Robot robot = loaded();
  std::vector<ScalingProblem> problems;
  for (const auto& p : halves()) problems.push_back(torque_problem(robot, *p, MotionLimits{}, default_grid(*p)));
  std::vector<std::unique_ptr<test::ToppraSolver>> solvers;
  for (const ScalingProblem& pr : problems) solvers.push_back(std::make_unique<test::ToppraSolver>(pr));
  double T = 0;
  for (auto _ : state) {
    T = 0;
    for (auto& s : solvers) {
      const test::ToppraScaling r = s->solve();
      if (!r.ok) state.SkipWithError(r.error.c_str());
      T += r.duration;
    }
    benchmark::DoNotOptimize(&T);
  }
  counters(state, T);
}

// End to end with the same model code: grid + lindelta's constraint rows from the
// model (torque_problem) + the solver; only the solver differs.
void BM_EndToEnd_Toppra(benchmark::State& state) {
  const Robot robot = loaded();
  const auto paths = halves();
  double T = 0;
  for (auto _ : state) {
    T = 0;
    for (const auto& p : paths) {
      const ScalingProblem pr = torque_problem(robot, *p, MotionLimits{}, default_grid(*p));
      test::ToppraSolver s(pr);
      const test::ToppraScaling r = s.solve();
      if (!r.ok) state.SkipWithError(r.error.c_str());
      T += r.duration;
    }
    benchmark::DoNotOptimize(&T);
  }
  counters(state, T);
}

// TOPP-RA through its own path and JointTorque interfaces (toppra_scaling): the
// way its users call it, with our model behind its computeInverseDynamics.
void BM_PickPlaceCycle_Toppra(benchmark::State& state) {
  const Robot robot = loaded();
  const auto paths = halves();
  const MotionLimits lim;
  std::vector<std::vector<double>> grids;
  for (const auto& p : paths) grids.push_back(default_grid(*p));
  double T = 0;
  for (auto _ : state) {
    T = 0;
    for (std::size_t k = 0; k < paths.size(); ++k) {
      const test::ToppraScaling r = test::toppra_scaling(robot, *paths[k], lim, grids[k]);
      if (!r.ok) state.SkipWithError(r.error.c_str());
      T += r.duration;
    }
    benchmark::DoNotOptimize(&T);  // by address: the register form corrupts a double here (benchmark 1.7, GCC 12)
  }
  counters(state, T);
}

// A planner without a dynamic model: constant limits |Ṗ| ≤ v, |P̈| ≤ a_max(v)
// that keep every limit everywhere in the workspace (range(0) = 1), or only in
// the box around the cycle (|x|, |y| ≤ 0.2 m, z in [-1.05, -0.9]; range(0) = 0);
// the v (and its a_max) giving the shortest cycle, time-optimal under them.
void BM_PickPlaceCycle_Kinematic(benchmark::State& state) {
  const Robot robot = loaded();
  const bool everywhere = state.range(0) == 1;
  const Vec3 lo = everywhere ? Vec3(-0.6, -0.6, -1.4) : Vec3(-0.2, -0.2, -1.05);
  const Vec3 hi = everywhere ? Vec3(0.6, 0.6, -0.5) : Vec3(0.2, 0.2, -0.9);
  double T = 0, v_best = 0, a_best = 0;
  int points = 0;
  for (auto _ : state) {
    const WorkspaceEnvelope env(robot, MotionLimits{}, lo, hi, 0.01);
    points = env.points();
    double best = 1e9;
    for (int k = 1; k <= 50; ++k) {
      const double v = env.max_velocity() * k / 50, a = env.max_acceleration(v);
      if (!(a > 0)) continue;
      double cyc = 0;
      for (const auto& p : halves()) cyc += solve_time_optimal(cartesian_problem(*p, v, a, default_grid(*p))).duration();
      if (cyc < best) best = cyc, v_best = v, a_best = a;
    }
    T = best;
  }
  counters(state, T);
  state.counters["v_mps"] = v_best;
  state.counters["a_mps2"] = a_best;
  state.counters["grid_points"] = points;
}

BENCHMARK(BM_PickPlaceCycle_TimeOptimal)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PickPlaceCycle_JerkLimited)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PickPlaceCycle_TimeOptimalScalingOnly)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PickPlaceCycle_Toppra)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Solver_Lindelta)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Solver_Toppra)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EndToEnd_Toppra)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PickPlaceJob)->Arg(10)->Arg(1000)->Arg(100000)->ArgName("cycles")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PickPlaceCycle_Kinematic)->Arg(1)->Arg(0)->ArgName("everywhere")->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
