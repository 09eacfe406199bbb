// The controller on the simulated robot, brought up to the point where it
// moves (the lifecycle in Moving): for tests and benchmarks that exercise
// Controller's read / update / write directly (a run's steps without its
// loop). Set-up allocates; tick() does not.
#pragma once
#include <memory>
#include <stdexcept>
#include <string>

#include "lindelta/config/load.hpp"
#include "lindelta/control/motion_check.hpp"
#include "lindelta/controller/controller.hpp"
#include "lindelta/run/bus_log_file.hpp"
#include "lindelta/run/record.hpp"
#include "lindelta/sim/rig.hpp"

namespace lindelta::test {

struct SimCycleFixture {
  lindelta::Setup setup;
  SpiralPath path;
  std::unique_ptr<sim::Rig> rig;
  std::unique_ptr<run::BusLogFile> bus_log;  // with a bus_log path: the controller talks through it
  std::unique_ptr<controller::Controller> ctl;
  std::unique_ptr<run::RecordLogger> logger;
  Motion motion;
  double T = 1e-3;

  // Configured, enabled and following `trajectory` from (0, 0, start_z).
  SimCycleFixture(DriveMode mode, const std::string& trajectory, const std::string& csv, bool keep_rows,
                  double start_z = -0.85, const std::string& bus_log_path = "",
                  sim::Engine engine = sim::Engine::Lindelta)
      : setup(load_setup(std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml")),
        path(*paper_trajectory(trajectory)) {
    setup.config.mode = mode;
    setup.config.sim.engine = engine;
    setup.robot.m_load = *path.payload();
    T = 1.0 / setup.config.cycle_rate;
    const Vec3 start(0, 0, start_z);
    rig = std::make_unique<sim::Rig>(setup.robot, setup.config.sim, setup.config.axis, start);
    if (!bus_log_path.empty()) bus_log = std::make_unique<run::BusLogFile>(rig->master_bus(), bus_log_path, "sim", false);
    ctl = std::make_unique<controller::Controller>(setup.robot, bus_log ? bus_log->bus() : rig->master_bus(),
                                                   master_config(setup.config), cycle_config(setup.config),
                                                   controller::make_law(mode, setup.config.gains));
    ctl->configure();
    logger = std::make_unique<run::RecordLogger>(csv, 1 << 16, keep_rows);
    for (int k = 0; k < 100 && !ctl->lifecycle().settled(); ++k) tick();
    if (!ctl->lifecycle().settled()) throw std::runtime_error("no feedback from the simulated drives");
    motion = plan_motion(setup.robot, start, path, path.duration(), setup.config.cycle_rate, motion_limits(setup.config));
    ctl->follow(&motion);
    if (!ctl->enable()) throw std::runtime_error("the controller does not enable");
    for (int k = 0; k < 200 && ctl->state() != controller::LifecycleState::Moving; ++k) tick();
    if (ctl->state() != controller::LifecycleState::Moving) throw std::runtime_error("the simulated drives did not enable");
  }

  // One cycle, its record to the logger, then the simulated drives and robot move on.
  const controller::CycleState& tick() noexcept {
    const can::Nanos now = rig->now();
    ctl->read(now);
    ctl->update(now);
    ctl->write(now);
    logger->push(ctl->record());
    rig->advance(T);
    return ctl->cycle_state();
  }
};

}  // namespace lindelta::test
