// The run of `lindelta_ctrl run`, step by step (run.cpp: set-up and the
// steps; runner_finish.cpp: the outcome, the report, leaving the bus).
#pragma once
#include <memory>
#include <string>

#include "background_plan.hpp"
#include "lindelta/can/socketcan_bus.hpp"
#include "lindelta/controller/controller.hpp"
#include "lindelta/run/bus_log_file.hpp"
#include "lindelta/run/run.hpp"
#include "lindelta/trajectory/payload.hpp"
#include "run_loop.hpp"

namespace lindelta::run::detail {

// What the options make of the setup: the path (or job), its payload, the mode.
struct Choice {
  std::shared_ptr<const Trajectory> path;
  EffectivePayload payload;
  ControllerConfig cfg;
  double duration = -1;
};

Choice choose(const Setup& setup, const RunOptions& opt);

// One run, step by step; each step returns false once the run is over.
class Runner {
 public:
  Runner(const Setup& setup, const RunOptions& opt);
  RunResult run();

 private:
  void say(const std::string& s) const {
    if (opt_.info) opt_.info(s);
  }
  void enter(const char* step) const {
    if (opt_.hooks.on_step) opt_.hooks.on_step(step);
  }
  void enter(RunStep s) {
    step_ = s;
    enter(to_string(s));
  }
  int signal() const { return opt_.stop ? opt_.stop->signal.load() : 0; }
  int node_of(int chain) const {
    return chain >= 0 ? ctl_->master().drive(static_cast<std::size_t>(chain)).node() : 0;
  }
  void open_bus();
  void start_report();
  bool abort(Cause cause, int node, const std::string& text);
  bool bring_up();
  bool read_start(Vec3& P0);
  // run_homing.cpp
  bool settle();       // PDOs with the drives disabled until every position is fresh
  bool referenced();   // every incremental axis referenced, else the run is refused
  bool home_drives();  // --home / home: CiA 402 homing, the positions checked after it
  void report_homing();
  void await_boot_up();  // a silent incremental drive: did it reboot (and lose its reference)?
  bool plan(const Vec3& P0);
  bool await_plan(detail::BackgroundPlan& job);
  void announce_motion();
  void move();
  RunResult finish();
  void outcome();
  void statistics();
  void leave_bus();
  std::string seen_while() const;

  const RunOptions& opt_;
  Robot robot_;
  Choice choice_;
  double period_;
  RunResult res_;
  RunStep step_ = RunStep::BringUp;
  std::string detail_, write_failure_;
  std::unique_ptr<sim::Rig> rig_;
  std::unique_ptr<can::SocketCanBus> socket_;
  std::unique_ptr<BusLogFile> bus_log_;  // outlives the controller, which talks through it
  can::Bus* bus_ = nullptr;
  std::unique_ptr<controller::Controller> ctl_;
  std::unique_ptr<RecordLogger> logger_;
  std::unique_ptr<detail::Loop> loop_;
  std::unique_ptr<Motion> motion_;
  can::Nanos t0_{0};
};

}  // namespace lindelta::run::detail
