// The control cycle on the simulated robot, brought up to the point where it
// moves (the lifecycle in Moving): for tests and benchmarks that exercise
// CycleController::step directly (the run's phases without its loop). Set-up
// allocates; tick() does not.
#pragma once
#include <memory>
#include <stdexcept>
#include <string>

#include "lindelta/config/load.hpp"
#include "lindelta/control/motion_check.hpp"
#include "lindelta/run/bus_log_file.hpp"
#include "lindelta/run/cycle.hpp"
#include "lindelta/run/sim_rig.hpp"

namespace lindelta::test {

struct SimCycleFixture {
  lindelta::Setup setup;
  SpiralPath path;
  std::unique_ptr<run::SimRig> rig;
  std::unique_ptr<run::BusLogFile> bus_log;  // with a bus_log path: the master talks through it
  std::unique_ptr<canopen::Master> master;
  std::unique_ptr<run::RecordLogger> logger;
  std::unique_ptr<run::Lifecycle> lifecycle;
  std::unique_ptr<run::CycleController> ctl;
  Motion motion;
  double T = 1e-3;

  // Configured, enabled and commanded to follow `trajectory` from (0, 0, start_z).
  SimCycleFixture(DriveMode mode, const std::string& trajectory, const std::string& csv, bool keep_rows,
                  double start_z = -0.85, const std::string& bus_log_path = "")
      : setup(load_setup(std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml")),
        path(*paper_trajectory(trajectory)) {
    setup.config.mode = mode;
    setup.robot.m_load = *path.payload();
    T = 1.0 / setup.config.cycle_rate;
    const Vec3 start(0, 0, start_z);
    rig = std::make_unique<run::SimRig>(setup.robot, setup.config, start);
    if (!bus_log_path.empty()) bus_log = std::make_unique<run::BusLogFile>(rig->master_bus(), bus_log_path, "sim", false);
    master = std::make_unique<canopen::Master>(bus_log ? bus_log->bus() : rig->master_bus(), master_config(setup.config));
    master->configure();
    master->start();
    logger = std::make_unique<run::RecordLogger>(csv, 1 << 16, keep_rows);
    lifecycle = std::make_unique<run::Lifecycle>(setup.config.lifecycle, T,
                                                 std::array<int, 3>{master->drive(0).node(), master->drive(1).node(),
                                                                    master->drive(2).node()});
    lifecycle->configured(rig->hub().now());
    ctl = std::make_unique<run::CycleController>(setup.robot, setup.config, *master, logger.get(), *lifecycle);
    for (int k = 0; k < 100 && !lifecycle->settled(); ++k) tick(0);
    if (!lifecycle->settled()) throw std::runtime_error("no feedback from the simulated drives");
    motion = plan_motion(setup.robot, start, path, path.duration(), setup.config.cycle_rate,
                         motion_limits(setup.config));
    ctl->set_motion(&motion);
    lifecycle->ready(rig->hub().now());
    lifecycle->enable(rig->hub().now());
    for (int k = 0; k < 200 && lifecycle->state() != run::LifecycleState::Moving; ++k) tick(0);
    if (lifecycle->state() != run::LifecycleState::Moving) throw std::runtime_error("the simulated drives did not enable");
  }

  // One cycle at motion time t, then the simulated drives and robot move on.
  const run::CycleState& tick(double t) noexcept {
    const run::CycleState& st = ctl->step(rig->hub().now(), t, 0);
    rig->advance(T);
    return st;
  }
};

}  // namespace lindelta::test
