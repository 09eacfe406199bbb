// The cost of one whole control cycle excluding the bus wait: Controller's
// read (TPDO decode, health, velocity estimate), update (model: IK/ID of the
// reference, FK of the measured state, M/c/G; supervision; control law) and
// write (RPDO encode + SYNC), and the record's ring push. The simulated drives
// and robot run between iterations and are not timed (manual timing).
#include <benchmark/benchmark.h>

#include <chrono>

#include "support/sim_cycle_fixture.hpp"

namespace {
using namespace lindelta;

void BM_WholeCycle(benchmark::State& state) {
  // The push is timed; the disk is not the point.
  test::SimCycleFixture fx(state.range(0) == 0 ? DriveMode::Csp : DriveMode::Cst, "load-x", "/dev/null", false);
  for (auto _ : state) {
    // The motion, then (clamped to its end) holding: the same work per cycle.
    const can::Nanos now = fx.rig->now();
    const auto t0 = std::chrono::steady_clock::now();
    fx.ctl->read(now);
    fx.ctl->update(now);
    fx.ctl->write(now);
    fx.logger->push(fx.ctl->record());
    const auto t1 = std::chrono::steady_clock::now();
    const auto& st = fx.ctl->cycle_state();
    benchmark::DoNotOptimize(st);
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
    fx.rig->advance(fx.T);
    if (st.fault) state.SkipWithError(st.reason);
  }
  fx.logger->finish();
}
BENCHMARK(BM_WholeCycle)->Arg(0)->Arg(1)->ArgName("mode_csp0_cst1")->UseManualTime();

}  // namespace
