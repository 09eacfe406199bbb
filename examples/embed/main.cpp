// lindelta inside a loop of one's own: the Controller at 1 kHz on the
// simulated robot (three simulated CiA 402 drives on an in-process CAN bus),
// one move from where the robot stands, then the drives powered off. On a
// real robot the bus is can::SocketCanBus("can0") instead of the rig.
//
//   embed [CONFIG.yaml]     exit 0 once the move is done and the drives are off
#include <cstdio>
#include <exception>

#include "lindelta/config/load.hpp"
#include "lindelta/control/motion_check.hpp"
#include "lindelta/controller/controller.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/rt/periodic.hpp"
#include "lindelta/sim/rig.hpp"
#include "lindelta/trajectory/moves.hpp"

using namespace lindelta;

int main(int argc, char** argv) try {
  const Setup setup = load_setup(argc > 1 ? argv[1] : LINDELTA_SOURCE_DIR "/config/lindelta.yaml");
  const ControllerConfig& cfg = setup.config;
  sim::Rig rig(setup.robot, cfg.sim, cfg.axis, Vec3(0, 0, -0.9));
  controller::Controller ctl(setup.robot, rig.master_bus(), master_config(cfg), cycle_config(cfg),
                             controller::make_law(cfg.mode, cfg.gains));
  ctl.configure();  // bring-up: NMT, SDO, PDOs (blocks; throws BringUpError naming the node)
  rt::PeriodicClock clock(static_cast<std::int64_t>(1e9 * ctl.period()));
  clock.start(rt::monotonic_ns());
  const auto cycle = [&] {  // one control cycle: noexcept, no allocation
    clock.wait();
    ctl.read(rig.now());
    ctl.update(rig.now());
    ctl.write(rig.now());
    rig.advance(ctl.period());
  };
  while (!ctl.lifecycle().settled() && !ctl.lifecycle().finished()) cycle();
  Data fk;  // plan the move (off the cycle: allocates, throws MoveError) from where the robot stands
  if (forward_kinematics(setup.robot, fk, ctl.measured_position()) != Status::Ok) return 1;
  MovePlanOptions opt;
  opt.limits = motion_limits(cfg);
  const MovePlan move = plan_moves(setup.robot, fk.P, {{.to = fk.P + Vec3(0.1, 0.05, -0.05)}}, opt);
  ctl.follow(&move);
  ctl.enable();
  while (!ctl.lifecycle().finished()) {
    if (ctl.following() && ctl.motion_time() > move.duration() + 0.1) ctl.disable();  // done: hold, then power off
    cycle();
  }
  ctl.release();
  std::printf("move %s: %llu cycles, lifecycle %s\n", ctl.cycle_state().fault ? ctl.cycle_state().reason : "done",
              static_cast<unsigned long long>(ctl.cycles()), controller::to_string(ctl.state()));
  return ctl.cycle_state().fault || ctl.state() != controller::LifecycleState::Released ? 1 : 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "embed: %s\n", e.what());
  return 1;
}
