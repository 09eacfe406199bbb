// The simulated robot's cost per 1 kHz control period, both engines
// (sim.engine: lindelta | pinocchio), at the shipped 10 substeps: one
// Plant::step of the robot moving along load-x in CSP (the cycle and the
// drives are brought up by the same fixture as the cycle benchmark; only the
// plant's step is timed). Paced at 1 kHz the plant must take well under 1 ms.
#include <benchmark/benchmark.h>

#include "lindelta/sim/pinocchio_plant.hpp"
#include "support/sim_cycle_fixture.hpp"

namespace {

using namespace lindelta;

void BM_PlantPeriod(benchmark::State& state) {
  const sim::Engine engine = state.range(0) ? sim::Engine::Pinocchio : sim::Engine::Lindelta;
  sim::use_pinocchio_engine();
  test::SimCycleFixture fx(DriveMode::Csp, "load-x", "/dev/null", false, -0.85, "", engine);
  for (int k = 1; k <= 200; ++k) fx.tick();  // moving
  std::array<sim::SimDrive*, 3> drives{&fx.rig->drive(0), &fx.rig->drive(1), &fx.rig->drive(2)};
  sim::Plant& plant = fx.rig->plant();
  for (auto _ : state) {
    const Status st = plant.step(drives, fx.T);
    benchmark::DoNotOptimize(st);
  }
  state.SetLabel(std::string(plant.engine()) + ", " + std::to_string(fx.setup.config.sim.substeps) + " substeps");
  state.counters["substeps"] = fx.setup.config.sim.substeps;
}

BENCHMARK(BM_PlantPeriod)->Arg(0)->Arg(1)->ArgName("pinocchio")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
