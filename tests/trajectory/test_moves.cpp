// Move lists and the pick-and-place cycle: planned within every limit at
// every sample (the exact model), at rest where they stop, each move named
// when it cannot be planned.
#include <gtest/gtest.h>

#include <algorithm>

#include "lindelta/trajectory/moves.hpp"
#include "lindelta/trajectory/torque_sample.hpp"

using namespace lindelta;

namespace lindelta {
void PrintTo(Profile p, std::ostream* os) { *os << to_string(p); }  // test names, not bytes
}  // namespace lindelta

namespace {

const Vec3 kPick(-0.1525, 0, -0.98), kPlace(0.1525, 0, -0.98);

double worst_ratio_at(const Robot& robot, const Trajectory& tr, const MotionLimits& lim, double phase, double rate) {
  Data data;
  TorqueSample s;
  double w = 0;
  for (double t = phase; t <= tr.duration(); t += 1 / rate) {
    EXPECT_EQ(evaluate(robot, data, tr.sample(t), s), Status::Ok);
    for (int i = 0; i < 3; ++i)
      w = std::max({w, std::abs(s.tau[i]) / lim.max_torque[i], std::abs(s.d_dot[i]) / lim.max_velocity,
                    std::abs(s.d_ddot[i]) / lim.max_acceleration});
  }
  return w;
}

class PickPlaceCycle : public ::testing::TestWithParam<Profile> {};

TEST_P(PickPlaceCycle, KeepsEveryLimitAtEverySampleAndRestsAtBothPoints) {
  Robot robot = reference_robot();
  PickPlace pp;
  pp.pick = kPick;
  pp.place = kPlace;
  MovePlanOptions opt;
  opt.profile = GetParam();
  const MovePlan plan = plan_moves(robot, kPick, pick_place_moves(pp), opt, 0.1);
  EXPECT_EQ(robot.m_load, 0.0);  // the caller's robot is not changed
  ASSERT_EQ(plan.moves().size(), 6u);
  ASSERT_EQ(plan.segments().size(), 2u);
  EXPECT_EQ(*plan.payload(), 0.1);
  Robot loaded = robot;
  loaded.m_load = 0.1;
  for (double phase : {0.0, 0.3e-3, 0.6e-3}) {
    const double w = worst_ratio_at(loaded, plan, opt.limits, phase, 1000);
    EXPECT_LE(w, 1.0);
    EXPECT_GT(w, 0.98);  // and they are used
  }
  // At rest at the place point (end of move 3) and back at the pick point.
  const TrajectoryPoint at_place = plan.sample(plan.spans()[2].arrive), end = plan.sample(plan.duration());
  EXPECT_LT((at_place.p - kPlace).norm(), 1e-9);
  EXPECT_LT(at_place.v.norm(), 1e-9);
  EXPECT_LT((end.p - kPick).norm(), 1e-9);
  EXPECT_LT(end.v.norm(), 1e-9);
  EXPECT_NEAR(plan.spans().back().end, plan.duration(), 1e-12);
  // The spans follow each other; the lifted corners are passed, not stopped at.
  for (std::size_t k = 1; k < plan.spans().size(); ++k) {
    EXPECT_NEAR(plan.spans()[k].begin, plan.spans()[k - 1].end, 1e-12);
    EXPECT_GT(plan.spans()[k].arrive, plan.spans()[k].begin);
  }
  EXPECT_GT(plan.sample(plan.spans()[0].arrive).v.norm(), 0.1);
  EXPECT_EQ(plan.move_at(plan.spans()[1].begin + 1e-6), 1);
  EXPECT_EQ(plan.part(plan.spans()[4].arrive - 1e-6).substr(0, 6), "move 5");
  // Mirror-symmetric cycle: both halves take the same time.
  const double half1 = plan.segments()[0].motion->duration(), half2 = plan.segments()[1].motion->duration();
  EXPECT_NEAR(half1, half2, 0.01 * half1);
  std::printf("%s: cycle %.4f s (%.1f cycles/min)\n", to_string(GetParam()), plan.duration(), 60 / plan.duration());
}

INSTANTIATE_TEST_SUITE_P(BothProfiles, PickPlaceCycle, ::testing::Values(Profile::TimeOptimal, Profile::JerkLimited),
                         [](const auto& i) { return i.param == Profile::TimeOptimal ? "time_optimal" : "jerk_limited"; });

TEST(Moves, JerkLimitedIsSlowerBlendsAreFasterThanStopsDwellsAddTheirTime) {
  const Robot robot = reference_robot();
  PickPlace pp;
  pp.pick = kPick;
  pp.place = kPlace;
  MovePlanOptions to, jl;
  jl.profile = Profile::JerkLimited;
  const double T_to = plan_moves(robot, kPick, pick_place_moves(pp), to, 0.1).duration();
  const double T_jl = plan_moves(robot, kPick, pick_place_moves(pp), jl, 0.1).duration();
  EXPECT_GT(T_jl, T_to);
  pp.blend = 0;  // sharp corners: a stop at each
  const double T_stops = plan_moves(robot, kPick, pick_place_moves(pp), to, 0.1).duration();
  EXPECT_GT(T_stops, T_to * 1.05);
  pp.blend = -1;
  pp.dwell = 0.2;
  const MovePlan dwell = plan_moves(robot, kPick, pick_place_moves(pp), to, 0.1);
  EXPECT_NEAR(dwell.duration(), T_to + 0.4, 1e-9);
  const TrajectoryPoint mid = dwell.sample(dwell.spans()[2].arrive + 0.1);
  EXPECT_LT((mid.p - kPlace).norm(), 1e-9);
  EXPECT_EQ(mid.v.norm(), 0.0);
}

// Repeated cycles share the two planned runs: memory grows by the moves'
// spans only, not by a path and a scaling per cycle (27 kB per cycle before).
TEST(Moves, RepeatedCyclesShareTheirPlannedRunsAndRepeatExactly) {
  const Robot robot = reference_robot();
  PickPlace pp;
  pp.pick = kPick;
  pp.place = kPlace;
  pp.cycles = 50;
  for (Profile profile : {Profile::TimeOptimal, Profile::JerkLimited}) {
    MovePlanOptions opt;
    opt.profile = profile;
    const MovePlan one = plan_moves(robot, kPick, pick_place_moves(PickPlace{kPick, kPlace, 0.025, -1, 0, 1}), opt, 0.1);
    const MovePlan many = plan_moves(robot, kPick, pick_place_moves(pp), opt, 0.1);
    ASSERT_EQ(many.segments().size(), 100u);
    for (std::size_t k = 2; k < many.segments().size(); ++k)
      EXPECT_EQ(many.segments()[k].motion, many.segments()[k % 2].motion) << "segment " << k;
    EXPECT_NEAR(many.duration(), 50 * one.duration(), 1e-9);
    // Cycle 37 moves exactly as cycle 1 does.
    for (double t = 0; t < one.duration(); t += 0.0137) {
      const TrajectoryPoint a = one.sample(t), b = many.sample(t + 36 * one.duration());
      EXPECT_LT((a.p - b.p).norm(), 1e-12);
      EXPECT_LT((a.v - b.v).norm(), 1e-9);
      // P̈ jumps where the time-optimal s̈ switches: the shifted time may fall on either side.
      const double e = std::min({(a.a - b.a).norm(), (one.sample(t - 1e-9).a - b.a).norm(),
                                 (one.sample(t + 1e-9).a - b.a).norm()});
      EXPECT_LT(e, 1e-5) << "t " << t;
    }
  }
}

TEST(Moves, AnUnreachableTargetIsAnErrorNamingTheMoveItsLineAndThePoint) {
  const Robot robot = reference_robot();
  std::vector<Move> moves{{Vec3(0, 0, -0.95), 0, 0, 4}, {Vec3(0.1, 0, -0.95), 0.01, 0, 5}, {Vec3(0.7, 0, -0.95), 0, 0, 6}};
  try {
    plan_moves(robot, Vec3(0, 0, -0.9), moves, MovePlanOptions{});
    FAIL() << "an unreachable target was planned";
  } catch (const MoveError& e) {
    EXPECT_EQ(e.move, 3);
    const std::string msg = e.what();
    EXPECT_NE(msg.find("move 3 (line 6, to [0.7, 0, -0.95])"), std::string::npos) << msg;
    EXPECT_NE(msg.find("at ("), std::string::npos) << msg;
    EXPECT_GT(e.point.x(), 0.1);
  }
}

// Planned from the first target (no start given): that target out of reach is
// move 1 with its line and point, not the move after it.
TEST(Moves, AnUnreachableFirstTargetNamesItsMoveLineAndPoint) {
  const std::vector<Move> moves{{Vec3(0, 0, -2), 0, 0, 2}, {Vec3(0.1, 0, -0.95), 0, 0, 3}};
  try {
    plan_moves(reference_robot(), moves.front().to, moves, MovePlanOptions{});
    FAIL() << "an unreachable target was planned";
  } catch (const MoveError& e) {
    EXPECT_EQ(e.move, 1);
    EXPECT_EQ(e.kind, LimitKind::Model);
    EXPECT_EQ(std::string(e.what()).rfind("move 1 (line 2, to [0, 0, -2]): at (0.0000, 0.0000, -2.0000) m: unreachable", 0),
              0u)
        << e.what();
  }
}

// A blended corner where the path turns back is a stop, not a refusal.
TEST(Moves, ABlendedReversalStopsThere) {
  const std::vector<Move> moves{{Vec3(0, 0, -0.95), 0.01, 0, 0}, {Vec3(0, 0, -1.0), 0, 0, 0}};
  const MovePlan plan = plan_moves(reference_robot(), Vec3(0, 0, -0.98), moves, MovePlanOptions{});
  ASSERT_EQ(plan.segments().size(), 2u);
  EXPECT_LT(plan.sample(plan.spans()[0].arrive).v.norm(), 1e-9);
  EXPECT_LT((plan.sample(plan.duration()).p - Vec3(0, 0, -1.0)).norm(), 1e-9);
}

TEST(Moves, TooLittleTorqueForGravityIsAnErrorNamingTheMove) {
  MovePlanOptions opt;
  opt.limits.max_torque = Vec3::Constant(0.05);
  try {
    plan_moves(reference_robot(), Vec3(0, 0, -0.9), {{Vec3(0.05, 0, -0.9), 0, 0, 0}}, opt);
    FAIL() << "planned with less torque than gravity needs";
  } catch (const MoveError& e) {
    EXPECT_EQ(e.move, 1);
    EXPECT_NE(std::string(e.what()).find("move 1 (to [0.05, 0, -0.9])"), std::string::npos) << e.what();
  }
}

}  // namespace
