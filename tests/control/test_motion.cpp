// The commanded motion: quintic joins, limits checked before anything moves.
#include <gtest/gtest.h>

#include "lindelta/control/motion_check.hpp"
#include "lindelta/trajectory/torque_sample.hpp"

using namespace lindelta;

namespace {

MotionLimits with_torque(double tau) {
  MotionLimits l;
  l.max_torque = Vec3::Constant(tau);
  return l;
}

TEST(Quintic, MeetsBothBoundaryStatesAndItsDerivativesAreConsistent) {
  TrajectoryPoint a, b;
  a.p = Vec3(0.1, -0.2, -0.9);
  a.v = Vec3(0.3, 0, -0.1);
  a.a = Vec3(-2, 1, 0);
  b.p = Vec3(-0.05, 0.02, -0.95);
  b.v = Vec3(-0.1, 0.2, 0);
  b.a = Vec3(3, 0, -1);
  const Quintic q = make_quintic(a, b, 0.7);
  const TrajectoryPoint s0 = sample(q, 0.0), s1 = sample(q, 0.7);
  EXPECT_LT((s0.p - a.p).norm() + (s0.v - a.v).norm() + (s0.a - a.a).norm(), 1e-14);
  EXPECT_LT((s1.p - b.p).norm() + (s1.v - b.v).norm() + (s1.a - b.a).norm(), 1e-12);
  const double h = 1e-6;
  for (double t = 0.05; t < 0.7; t += 0.1) {
    EXPECT_LT(((sample(q, t + h).p - sample(q, t - h).p) / (2 * h) - sample(q, t).v).norm(), 1e-8);
    EXPECT_LT(((sample(q, t + h).v - sample(q, t - h).v) / (2 * h) - sample(q, t).a).norm(), 1e-7);
  }
}

class PlannedMotion : public ::testing::TestWithParam<const char*> {};

TEST_P(PlannedMotion, StartsAndEndsAtRestAndJoinsThePathSmoothly) {
  const SpiralPath path = *paper_trajectory(GetParam());
  Robot robot = reference_robot();
  robot.m_load = *path.payload();
  const MotionLimits limits = with_torque(1.91);
  const Vec3 home(0.02, -0.01, -0.90);
  const Motion m = plan_motion(robot, home, path, path.duration(), 1000.0, limits);
  EXPECT_FALSE(check_motion(robot, m, 1000.0, limits));
  const TrajectoryPoint start = sample(m, 0.0), end = sample(m, m.t_end());
  EXPECT_LT((start.p - home).norm(), 1e-14);
  EXPECT_LT(start.v.norm() + start.a.norm(), 1e-14);
  EXPECT_LT(end.v.norm() + end.a.norm(), 1e-9);
  for (double tj : {m.t_entry(), m.t_path(), m.t_stop()}) {  // no jump in p, v or a at the joins
    const TrajectoryPoint before = sample(m, tj - 1e-9), after = sample(m, tj);
    EXPECT_LT((after.p - before.p).norm(), 1e-8);
    EXPECT_LT((after.v - before.v).norm(), 1e-7);
    EXPECT_LT((after.a - before.a).norm(), 1e-5);
  }
  // The path part is the paper's path itself, time-shifted.
  for (double t = 0; t < path.duration(); t += 0.1)
    EXPECT_LT((sample(m, m.t_path() + t).p - sample(path, t).p).norm(), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(PaperPaths, PlannedMotion, ::testing::Values("spiral", "load-x", "load-y"));

TEST(PlanMotion, RefusesAPathThatLeavesTheWorkspaceNamingTimeAndMargin) {
  SpiralPath wide = *paper_trajectory("load-x");
  wide.rho_x = -0.4;  // sweeps out to 0.8 m: past what the links reach
  const Robot robot = reference_robot();
  MotionLimits free = with_torque(100);  // no limit before the workspace's edge
  free.max_velocity = 100;
  free.max_acceleration = 1e4;
  try {
    plan_motion(robot, Vec3(0, 0, -0.98), wide, wide.duration(), 1000.0, free);
    FAIL() << "a path out of the workspace was accepted";
  } catch (const MotionError& e) {
    EXPECT_EQ(e.violation.segment, "path");
    EXPECT_EQ(e.kind(), LimitKind::Model);  // not a limit: no time scaling would help
    EXPECT_GT(e.violation.t, 1.0);  // after the approach (at least 1 s)
    const std::string msg = e.what();
    EXPECT_NE(msg.find("singular configuration (min e·s = "), std::string::npos) << msg;
    EXPECT_NE(msg.find("t = "), std::string::npos) << msg;
  }
}

TEST(PlanMotion, RefusesAPathOverTheTorqueLimitNamingTheLimit) {
  const SpiralPath path = *paper_trajectory("load-x");
  Robot robot = reference_robot();
  robot.m_load = *path.payload();
  try {
    plan_motion(robot, Vec3(0, 0, -0.98), path, path.duration(), 1000.0, with_torque(0.8));
    FAIL() << "a path needing 1.3 N·m was accepted with a 0.8 N·m limit";
  } catch (const MotionError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("motor 1 torque"), std::string::npos) << msg;
    EXPECT_NE(msg.find("limit 0.8"), std::string::npos) << msg;
    EXPECT_EQ(e.violation.chain, 0);  // motor 1 carries the load-x peak
    EXPECT_EQ(e.kind(), LimitKind::Torque);
  }
}

TEST(PlanMotion, RefusesASliderSpeedOverTheLimit) {
  const SpiralPath path = *paper_trajectory("load-y");
  MotionLimits slow = with_torque(5);
  slow.max_velocity = 0.5;  // load-y needs 0.71 m/s
  try {
    plan_motion(reference_robot(), Vec3(0, 0, -0.98), path, path.duration(), 1000.0, slow);
    FAIL();
  } catch (const MotionError& e) {
    EXPECT_NE(std::string(e.what()).find(" speed "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("> limit 0.5 m/s"), std::string::npos) << e.what();
    EXPECT_EQ(e.kind(), LimitKind::Velocity);
  }
}

TEST(TrajectoryInterface, ThePaperPathsThroughItAreTheirFormula) {
  for (const char* name : {"spiral", "load-x", "load-y"}) {
    const SpiralPath path = *paper_trajectory(name);
    const Trajectory& tr = path;
    EXPECT_EQ(tr.name(), name);
    EXPECT_EQ(tr.duration(), 2.0);
    EXPECT_EQ(*tr.payload(), std::string_view(name) == "spiral" ? 0.0 : 0.1);
    for (double t = 0; t <= 2.0; t += 0.01) {
      const TrajectoryPoint a = tr.sample(t), b = sample(path, t);
      EXPECT_EQ(a.t, t);
      EXPECT_EQ(a.p, b.p);
      EXPECT_EQ(a.v, b.v);
      EXPECT_EQ(a.a, b.a);
    }
    // Outside [0, T]: the nearest end state (the formula itself goes on).
    EXPECT_EQ(tr.sample(2.5).p, sample(path, 2.0).p);
    EXPECT_EQ(tr.sample(-1.0).v, sample(path, 0.0).v);
    EXPECT_NE(sample(path, 2.5).p, sample(path, 2.0).p);
  }
}

// A trajectory a user writes: a rest-to-rest quintic line with two named parts.
class UserLine final : public Trajectory {
 public:
  UserLine(const Vec3& a, const Vec3& b, double T) {
    TrajectoryPoint from, to;
    from.p = a;
    to.p = b;
    q_ = make_quintic(from, to, T);
  }
  double duration() const noexcept override { return q_.T; }
  TrajectoryPoint sample(double t) const noexcept override { return lindelta::sample(q_, t); }
  std::string_view name() const noexcept override { return "user line"; }
  std::string part(double t) const override { return t < q_.T / 2 ? "first half" : "second half"; }

 private:
  Quintic q_;
};

TEST(PlanMotion, TakesAnyTrajectoryAndSkipsRampsItDoesNotNeed) {
  const Robot robot = reference_robot();
  const Vec3 a(0.0, 0.0, -0.90), b(0.1, 0.05, -0.95);
  const UserLine line(a, b, 0.8);
  // Starting where the line starts, at rest: the motion is the line itself.
  const Motion m = plan_motion(robot, a, line, -1, 1000.0, with_torque(1.91));
  EXPECT_EQ(m.approach.T, 0.0);
  EXPECT_EQ(m.entry.T, 0.0);
  EXPECT_EQ(m.stop.T, 0.0);
  EXPECT_EQ(m.duration(), 0.8);
  EXPECT_EQ(m.name(), "user line");
  for (double t = 0; t <= 0.8; t += 0.05) EXPECT_LT((m.sample(t).p - line.sample(t).p).norm(), 1e-15);
  EXPECT_FALSE(check_motion(robot, m, 1000.0, with_torque(1.91)));
  EXPECT_FALSE(check_motion(robot, line, 1000.0, with_torque(1.91)));
  // From elsewhere: an approach to its start, still no entry ramp or stop.
  const Motion m2 = plan_motion(robot, Vec3(-0.05, 0, -0.88), line, -1, 1000.0, with_torque(1.91));
  EXPECT_GT(m2.approach.T, 0.5);
  EXPECT_EQ(m2.entry.T, 0.0);
  EXPECT_LT((m2.sample(m2.t_path() + 0.3).p - line.sample(0.3).p).norm(), 1e-15);
  EXPECT_EQ(m2.part(0.1), "approach");
  EXPECT_EQ(m2.part(m2.t_path() + 0.7), "path: second half");
}

TEST(PlanMotion, NamesThePartOfAPathThatFails) {
  const Robot robot = reference_robot();
  const UserLine line(Vec3(0, 0, -0.9), Vec3(0.3, 0, -0.9), 0.1);  // 0.3 m in 0.1 s: far too fast
  try {
    plan_motion(robot, Vec3(0, 0, -0.9), line, -1, 1000.0, with_torque(1.91));
    FAIL() << "a too fast path was accepted";
  } catch (const MotionError& e) {
    EXPECT_EQ(e.violation.segment, "path: first half");
    const std::string msg = e.what();
    EXPECT_NE(msg.find("(path: first half)"), std::string::npos) << msg;
  }
}

// The approach takes longer while a limit is exceeded (the violation's kind
// says so), and gives up at once on what time cannot cure.
TEST(PlanMotion, AnApproachTooFastForALimitTakesLonger) {
  const Robot robot = reference_robot();
  const UserLine line(Vec3(0.1, 0, -0.95), Vec3(0.15, 0, -0.95), 0.8);
  MotionLimits hasty = with_torque(1.91);
  hasty.approach_speed = 20;  // the shortest approach, 0.5 s over 0.2 m: up to 0.75 m/s of the platform
  hasty.max_velocity = 0.3;   // the line itself needs less than 0.15 m/s of a slider
  const Motion m = plan_motion(robot, Vec3(-0.1, 0, -0.9), line, -1, 1000.0, hasty);
  EXPECT_GE(m.approach.T, 0.5 * 1.5);  // retried at least once
  EXPECT_FALSE(check_motion(robot, m, 1000.0, hasty));
  try {
    plan_motion(robot, Vec3(0.6, 0, -0.9), line, -1, 1000.0, hasty);
    FAIL() << "an approach from out of reach was planned";
  } catch (const MotionError& e) {
    EXPECT_EQ(e.kind(), LimitKind::Model);
    EXPECT_EQ(e.violation.t, 0.0);
    EXPECT_EQ(e.violation.segment, "approach");
  }
}

TEST(PlanMotion, RefusesAnUnreachableStart) {
  EXPECT_THROW(plan_motion(reference_robot(), Vec3(0, 0, -0.5), *paper_trajectory("spiral"), 2.0, 1000.0,
                           with_torque(5)),
               MotionError);
}

}  // namespace
