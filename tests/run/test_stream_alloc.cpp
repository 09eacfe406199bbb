// Streamed moves: a planner thread plans and submits moves while the loop
// runs on the simulated robot; the cycle (stream hand-over, model, control
// law, PDOs, ring push, simulated drives and robot) allocates nothing, the
// moves run one after another without a jump, the robot holds when the queue
// runs dry and ends where the last move ends.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "support/count_allocations.hpp"
#include "lindelta/config/load.hpp"
#include "lindelta/control/motion_check.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/controller/controller.hpp"
#include "lindelta/controller/move_stream.hpp"
#include "lindelta/run/record.hpp"
#include "lindelta/sim/rig.hpp"
#include "lindelta/trajectory/moves.hpp"

using namespace lindelta;

namespace {

void stream_moves(DriveMode mode) {
  Setup setup = load_setup(std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml");
  setup.config.mode = mode;
  setup.robot.m_load = 0.1;
  const double T = 1.0 / setup.config.cycle_rate;
  const Vec3 home(0, 0, -0.95);
  sim::Rig rig(setup.robot, setup.config.sim, setup.config.axis, home);
  controller::Controller ctl(setup.robot, rig.master_bus(), master_config(setup.config), cycle_config(setup.config),
                             controller::make_law(mode, setup.config.gains));
  ctl.configure();
  run::RecordLogger logger(::testing::TempDir() + "/stream-run.csv", 1 << 16, true);
  controller::MoveStream stream(home, 8);
  ctl.follow(&stream);
  const auto tick = [&]() -> const controller::CycleState& {
    const can::Nanos now = rig.now();
    ctl.read(now);
    ctl.update(now);
    ctl.write(now);
    if (ctl.state() >= controller::LifecycleState::Enabling) logger.push(ctl.record());
    rig.advance(T);
    return ctl.cycle_state();
  };
  for (int k = 0; k < 100 && !ctl.lifecycle().settled(); ++k) tick();
  ASSERT_TRUE(ctl.enable());
  for (int k = 0; k < 200 && ctl.state() != controller::LifecycleState::Moving; ++k) tick();
  ASSERT_EQ(ctl.state(), controller::LifecycleState::Moving);
  tick();  // the first Move cycle outside the count

  // The planner: pick-and-place style moves, each planned from where the
  // previous one ends; a pause in the middle lets the queue run dry.
  const std::vector<Vec3> targets{{-0.12, 0, -0.98}, {0.12, 0.05, -0.98}, {0.0, -0.1, -0.93}, {0.1, 0.1, -1.0},
                                  {-0.1, 0.0, -0.95}, {0.05, -0.05, -0.98}, {0.0, 0.0, -0.95}};
  MovePlanOptions opt;
  opt.profile = Profile::JerkLimited;
  opt.limits = motion_limits(setup.config);
  opt.margin = ctl.law().torque_headroom();  // room for the computed-torque feedback
  std::atomic<bool> planner_done{false}, loop_over{false};
  std::string planner_error;
  std::thread planner([&] {
    try {
      for (std::size_t i = 0; i < targets.size(); ++i) {
        opt.profile = i % 2 ? Profile::TimeOptimal : Profile::JerkLimited;
        std::unique_ptr<const Trajectory> move =
            std::make_unique<MovePlan>(plan_moves(setup.robot, stream.end_pose(), {{targets[i], 0, 0, 0}}, opt, 0.1));
        while (!stream.submit(move) && !loop_over) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        if (i == 3) {  // let the queue run dry for a while
          while (stream.finished() < 4 && !loop_over) std::this_thread::sleep_for(std::chrono::milliseconds(1));
          std::this_thread::sleep_for(std::chrono::milliseconds(30));
        }
      }
    } catch (const std::exception& e) {
      planner_error = e.what();
    }
    planner_done = true;
  });

  Eigen::internal::set_is_malloc_allowed(false);
  std::size_t allocations = 0;
  bool held_between = false;
  Vec3 prev_ref = home;
  double worst_step = 0;
  long cycles = 0;
  {
    const test::ThreadAllocationScope scope;
    const auto t_start = std::chrono::steady_clock::now();
    while (!(planner_done && stream.finished() == stream.submitted() && stream.holding()) &&
           std::chrono::steady_clock::now() - t_start < std::chrono::seconds(60)) {
      const controller::CycleState& st = tick();
      if (st.fault) break;
      // The reference the cycle follows never jumps: at most v·T per period.
      const Vec3 ref = stream.sample(ctl.motion_time()).p;
      worst_step = std::max(worst_step, (ref - prev_ref).norm());
      prev_ref = ref;
      held_between = held_between || (stream.finished() == 4 && stream.holding());
      ++cycles;
      // Real time for the planner thread to keep up (the loop itself is unpaced).
      if (cycles % 50 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    allocations = scope.count();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  loop_over = true;  // a fault ended the loop early: the planner must not wait for moves that never finish
  planner.join();
  ASSERT_TRUE(planner_error.empty()) << planner_error;
  EXPECT_FALSE(ctl.cycle_state().fault) << ctl.cycle_state().reason;
  EXPECT_EQ(allocations, 0u) << "allocations in " << cycles << " cycles";
  EXPECT_EQ(stream.submitted(), targets.size());
  EXPECT_EQ(stream.started(), targets.size());
  EXPECT_EQ(stream.finished(), targets.size());
  EXPECT_TRUE(held_between) << "the queue never ran dry";
  EXPECT_LT(worst_step, 3.5 * T);  // path speed ≤ ~3 m/s
  // Hold a little, then the robot is where the last move ended.
  for (int k = 0; k < 300; ++k) tick();
  Data data;
  ASSERT_EQ(joint_state(setup.robot, data, ctl.measured_position(), Vec3::Zero()), Status::Ok);
  EXPECT_LT((data.P - targets.back()).norm(), mode == DriveMode::Csp ? 0.1e-3 : 0.5e-3);
  logger.finish();
  EXPECT_EQ(logger.dropped(), 0u);
  double worst_tracking = 0;
  for (const run::CycleRecord& r : logger.rows())
    if (r.segment == run::Segment::Path) worst_tracking = std::max(worst_tracking, (r.d_ref - r.d).cwiseAbs().maxCoeff());
  // CST: a time-optimal move switches the torque from one bound to the other
  // within a cycle, and the computed-torque law sees the state a period late
  // through a velocity estimate that lags: its error peaks there (measured
  // 1.6 mm with the 5 % torque headroom; CSP's drive loop 0.2 mm).
  EXPECT_LT(worst_tracking, mode == DriveMode::Csp ? 0.3e-3 : 2.0e-3);
  std::printf("%s: %ld cycles, %zu moves, peak tracking %.3f mm\n", mode == DriveMode::Csp ? "csp" : "cst", cycles,
              targets.size(), worst_tracking * 1e3);
}

TEST(StreamedMoves, CspFromAnotherThreadWithoutAllocationInTheCycle) { stream_moves(DriveMode::Csp); }
TEST(StreamedMoves, CstFromAnotherThreadWithoutAllocationInTheCycle) { stream_moves(DriveMode::Cst); }

TEST(MoveStream, RefusesAMoveThatDoesNotStartWhereThePreviousEnds) {
  controller::MoveStream stream(Vec3(0, 0, -0.95));
  std::unique_ptr<const Trajectory> move = std::make_unique<MovePlan>(
      plan_moves(reference_robot(), Vec3(0.05, 0, -0.95), {{Vec3(0.1, 0, -0.95), 0, 0, 0}}, MovePlanOptions{}));
  EXPECT_THROW(stream.submit(move), std::invalid_argument);
  EXPECT_TRUE(move);  // still the caller's
}

}  // namespace
