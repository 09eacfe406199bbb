// A motion controller of one's own on lindelta: a planner thread plans
// pick-and-place moves (time-optimal under the motor torque limits, or
// jerk-limited) while the fixed-rate loop follows them on the simulated robot
// (three simulated CiA 402 drives on an in-process CAN bus, the robot's
// forward dynamics). Moves go to the loop through a lock-free queue; the loop
// allocates, locks and throws nothing and holds the pose when the queue runs
// dry.
//
//   stream_moves [CONFIG.yaml] [--cycles N] [--jerk-limited] [--no-pace]
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <thread>
#include <vector>

#include "lindelta/config/load.hpp"
#include "lindelta/control/motion_check.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/controller/controller.hpp"
#include "lindelta/controller/move_stream.hpp"
#include "lindelta/rt/periodic.hpp"
#include "lindelta/sim/rig.hpp"
#include "lindelta/trajectory/moves.hpp"

using namespace lindelta;

int main(int argc, char** argv) {
  std::string config = std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml";
  int cycles = 5;
  bool pace = true, jerk_limited = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--cycles") && i + 1 < argc) cycles = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--jerk-limited")) jerk_limited = true;
    else if (!std::strcmp(argv[i], "--no-pace")) pace = false;
    else if (argv[i][0] != '-') config = argv[i];
    else {
      std::fprintf(stderr, "usage: stream_moves [CONFIG.yaml] [--cycles N] [--jerk-limited] [--no-pace]\n");
      return 2;
    }
  }
  try {
    // Set-up (may allocate and throw): the robot, the bus, the drives.
    const Setup setup = load_setup(config);
    const ControllerConfig& cfg = setup.config;
    const Vec3 pick(-0.1525, 0, -0.98);
    sim::Rig rig(setup.robot, cfg.sim, cfg.axis, pick);
    controller::Controller ctl(setup.robot, rig.master_bus(), master_config(cfg), cycle_config(cfg),
                               controller::make_law(cfg.mode, cfg.gains));
    ctl.set_payload(0.1);
    ctl.configure();
    // Moves arrive through this queue while the loop runs; the controller follows them.
    controller::MoveStream stream(pick);
    ctl.follow(&stream);
    const double T = ctl.period();
    rt::PeriodicClock clock(static_cast<std::int64_t>(T * 1e9 + 0.5));
    clock.start(rt::monotonic_ns());
    const auto tick = [&]() -> const controller::CycleState& {  // one control cycle: noexcept work only
      if (pace) clock.wait();
      ctl.read(rig.now());
      ctl.update(rig.now());
      ctl.write(rig.now());
      rig.advance(T);
      return ctl.cycle_state();
    };
    for (int k = 0; k < 100 && !ctl.lifecycle().settled(); ++k) tick();
    if (!ctl.enable()) throw std::runtime_error("no feedback from the simulated drives");
    for (int k = 0; k < 500 && ctl.state() != controller::LifecycleState::Moving; ++k) tick();
    if (ctl.state() != controller::LifecycleState::Moving) throw std::runtime_error("the simulated drives did not enable");

    // The planner: place points along a row, each half-cycle planned from
    // where the previous move ends, while the loop runs.
    MovePlanOptions opt;
    opt.profile = jerk_limited ? Profile::JerkLimited : Profile::TimeOptimal;
    opt.limits = motion_limits(cfg);
    opt.margin = std::max(opt.margin, ctl.law().torque_headroom());
    std::atomic<bool> done{false};
    std::string error;
    std::vector<double> plan_ms;
    std::thread planner([&] {
      try {
        for (int c = 0; c < cycles; ++c) {
          const Vec3 place(0.1525, -0.06 + 0.03 * (c % 5), -0.98);
          for (const Vec3& to : {place, pick}) {
            const Vec3 from = stream.end_pose(), up(0, 0, 0.025);
            const auto t0 = std::chrono::steady_clock::now();
            std::unique_ptr<const Trajectory> move = std::make_unique<MovePlan>(plan_moves(
                setup.robot, from, {{from + up, 0.0125, 0, 0}, {to + up, 0.0125, 0, 0}, {to, 0, 0, 0}}, opt, 0.1));
            plan_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
            while (!stream.submit(move)) std::this_thread::sleep_for(std::chrono::milliseconds(2));
          }
        }
      } catch (const std::exception& e) {
        error = e.what();
      }
      done = true;
    });

    // The loop: until every move has run and the robot holds the last pose.
    double worst = 0;
    std::uint64_t hold_cycles = 0;
    const double t_begin = ctl.motion_time();
    while (!(done && stream.finished() == stream.submitted() && stream.holding())) {
      const controller::CycleState& st = tick();
      if (st.fault) {
        error = st.reason;
        break;
      }
      hold_cycles += stream.holding();
      Data ref;
      if (inverse_kinematics(setup.robot, ref, stream.sample(ctl.motion_time() - 2 * T).p) == Status::Ok)
        worst = std::max(worst, (ref.d - ctl.measured_position()).cwiseAbs().maxCoeff());
    }
    const double busy = ctl.motion_time() - t_begin;
    planner.join();
    ctl.disable();  // hold the last pose to standstill, then power off
    while (!ctl.lifecycle().finished()) tick();
    ctl.release();
    if (!error.empty()) {
      std::fprintf(stderr, "stream_moves: %s\n", error.c_str());
      return 1;
    }
    double plan_max = 0, plan_sum = 0;
    for (double ms : plan_ms) plan_max = std::max(plan_max, ms), plan_sum += ms;
    std::printf("%d pick-and-place cycles (%s, 0.1 kg): %llu moves streamed in %.3f s, %.1f cycles/min\n", cycles,
                to_string(opt.profile), static_cast<unsigned long long>(stream.finished()), busy, 60.0 * cycles / busy);
    std::printf("planning per move: mean %.2f ms, max %.2f ms; loop held the pose for %llu cycles\n",
                plan_sum / plan_ms.size(), plan_max, static_cast<unsigned long long>(hold_cycles));
    std::printf("peak slider tracking error %.3f mm; %llu cycles of %.0f µs, %llu overruns\n", worst * 1e3,
                static_cast<unsigned long long>(ctl.cycles()), T * 1e6,
                static_cast<unsigned long long>(clock.overruns()));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stream_moves: %s\n", e.what());
    return 1;
  }
}
