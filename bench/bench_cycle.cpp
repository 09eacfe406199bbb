// The cost of one whole control cycle excluding the bus wait: TPDO decode,
// model (IK/ID of the reference, FK of the measured state, M/c/G), control law,
// RPDO encode + SYNC, ring push. The simulated drives and robot run between
// iterations and are not timed (manual timing around CycleController::step).
#include <benchmark/benchmark.h>

#include <chrono>

#include "lindelta/config/load.hpp"
#include "lindelta/motion_check.hpp"
#include "lindelta/run/cycle.hpp"
#include "lindelta/run/sim_rig.hpp"

namespace {
using namespace lindelta;

void BM_WholeCycle(benchmark::State& state) {
  const DriveMode mode = state.range(0) == 0 ? DriveMode::Csp : DriveMode::Cst;
  Setup setup = load_setup(std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml");
  setup.config.mode = mode;
  const SpiralPath path = *paper_trajectory("load-x");
  setup.robot.m_load = path.payload;
  run::SimRig rig(setup.robot, setup.config, Vec3(0, 0, -0.98));
  canopen::Master master(rig.master_bus(), canopen::make_master_config(setup.config, setup.robot));
  master.configure();
  master.start();
  run::RecordLogger logger("/dev/null", 1 << 16, false);  // the push is timed; the disk is not the point
  run::CycleController ctl(setup.robot, setup.config, master, &logger);
  const double T = 1.0 / setup.config.cycle_rate;
  for (int k = 0; k < 50 && !ctl.state().feedback; ++k) {
    ctl.step(rig.hub().now(), 0, 0);
    rig.advance(T);
  }
  const Motion motion = plan_motion(setup.robot, Vec3(0, 0, -0.98), path, path.duration, setup.config.cycle_rate,
                                    setup.config.limits, ctl.torque_limit());
  ctl.set_motion(&motion);
  ctl.command(run::Command::Enable);
  for (int k = 0; k < 200 && !ctl.state().all_enabled; ++k) {
    ctl.step(rig.hub().now(), 0, 0);
    rig.advance(T);
  }
  ctl.command(run::Command::Move);
  long k = 0;
  const long n = static_cast<long>(motion.t_end() / T);
  for (auto _ : state) {
    const double t = static_cast<double>(k++ % n) * T;  // the whole motion, over and over
    const auto t0 = std::chrono::steady_clock::now();
    const auto& st = ctl.step(rig.hub().now(), t, 0);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(st);
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
    rig.advance(T);
    if (st.fault) state.SkipWithError(st.reason);
  }
  logger.finish();
}
BENCHMARK(BM_WholeCycle)->Arg(0)->Arg(1)->ArgName("mode_csp0_cst1")->UseManualTime();

}  // namespace
