// The cost of one whole control cycle excluding the bus wait: TPDO decode,
// model (IK/ID of the reference, FK of the measured state, M/c/G), control law,
// RPDO encode + SYNC, ring push. The simulated drives and robot run between
// iterations and are not timed (manual timing around CycleController::step).
#include <benchmark/benchmark.h>

#include <chrono>

#include "support/sim_cycle_fixture.hpp"

namespace {
using namespace lindelta;

void BM_WholeCycle(benchmark::State& state) {
  // The push is timed; the disk is not the point.
  test::SimCycleFixture fx(state.range(0) == 0 ? DriveMode::Csp : DriveMode::Cst, "load-x", "/dev/null", false);
  long k = 0;
  for (auto _ : state) {
    // The motion, then (clamped to its end) holding: the same work per cycle.
    const double t = static_cast<double>(k++) * fx.T;
    const auto t0 = std::chrono::steady_clock::now();
    const auto& st = fx.ctl->step(fx.rig->hub().now(), t, 0);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(st);
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
    fx.rig->advance(fx.T);
    if (st.fault) state.SkipWithError(st.reason);
  }
  fx.logger->finish();
}
BENCHMARK(BM_WholeCycle)->Arg(0)->Arg(1)->ArgName("mode_csp0_cst1")->UseManualTime();

}  // namespace
