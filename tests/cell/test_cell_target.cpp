// The cell's target as the cycle drives it: parts followed in order on the
// warp clock, the same path under any override, a stop on the path, a jog
// that stops at the dead-man and before the workspace ends.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "lindelta/cell/cell_target.hpp"
#include "lindelta/config/load.hpp"
#include "lindelta/control/motion_check.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/trajectory/moves.hpp"

namespace {

using namespace lindelta;
using namespace lindelta::cell;

constexpr double T = 1e-3;

struct CellTargetTest : ::testing::Test {
  lindelta::Setup setup = load_setup(LINDELTA_SOURCE_DIR "/config/lindelta.yaml");
  MovePlanOptions options() const {
    MovePlanOptions o;
    o.limits = motion_limits(setup.config);
    return o;
  }
  Part part(const Vec3& from, const Vec3& to, std::uint64_t job, Profile profile = Profile::TimeOptimal) const {
    MovePlanOptions o = options();
    o.profile = profile;
    Part p;
    p.motion = new MovePlan(plan_moves(setup.robot, from, {Move{to, 0, 0, 0}}, o));
    p.job = job;
    p.target = to;
    return p;
  }
  TargetConfig config() const {
    TargetConfig c;
    c.period = T;
    c.slider_velocity = setup.config.limits.max_velocity;
    return c;
  }
  // Distance of p from the segment a–b.
  static double off_line(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 u = (b - a).normalized();
    return (p - a - u * (p - a).dot(u)).norm();
  }
};

TEST_F(CellTargetTest, PartsRunInOrderAndReachTheirTargets) {
  const Vec3 a(0, 0, -0.85), b(0.05, 0, -0.85), c(0.05, 0.04, -0.9);
  CellTarget t(setup.robot, config(), a);
  ASSERT_TRUE(t.submit(part(a, b, 1)));
  ASSERT_TRUE(t.submit(part(b, c, 2)));
  int done = 0;
  double h = 0;
  for (int k = 0; k < 5000 && done < 2; ++k, h += T) {
    t.advance(h);
    for (int e = 0; e < t.events(); ++e)
      if (t.event(e).kind == EventKind::Done) {
        EXPECT_EQ(t.event(e).job, static_cast<std::uint64_t>(done + 1));
        EXPECT_EQ(t.event(e).outcome, Outcome::Reached);
        ++done;
      }
    t.clear_events();
  }
  ASSERT_EQ(done, 2);
  EXPECT_LT((t.sample(h).p - c).norm(), 1e-12);
  EXPECT_LT((t.rest() - c).norm(), 1e-12);
  EXPECT_TRUE(t.idle());
}

// Override 0.5 from the start: the same path, twice as long; the velocity is
// the planned one at the warped time, halved.
TEST_F(CellTargetTest, OverrideKeepsThePathAndStretchesTime) {
  const Vec3 a(0, 0, -0.85), b(0.08, -0.03, -0.88);
  const MovePlan plan = plan_moves(setup.robot, a, {Move{b, 0, 0, 0}}, options());
  CellTarget t(setup.robot, config(), a);
  t.set_override(0.5);
  t.advance(0);
  t.advance(0.1);  // set while nothing moves: in force at once
  for (double h = 0.2; h < 0.3; h += T) t.advance(h);
  ASSERT_NEAR(t.override_now(), 0.5, 1e-12);
  ASSERT_TRUE(t.submit(part(a, b, 1)));
  double start = -1, end = -1, h = 0.3;
  for (; h < 10 && end < 0; h += T) {
    t.advance(h);
    for (int e = 0; e < t.events(); ++e) {
      if (t.event(e).kind == EventKind::Started) start = h;
      if (t.event(e).kind == EventKind::Done) end = h;
    }
    t.clear_events();
    const TrajectoryPoint p = t.sample(h);
    EXPECT_LT(off_line(p.p, a, b), 1e-9);
  }
  ASSERT_GT(start, 0);
  EXPECT_NEAR(end - start, 2 * plan.duration(), 2 * T);
  const double mid = start + plan.duration();  // τ = duration / 2
  EXPECT_LT((t.sample(mid).p - plan.sample(plan.duration() / 2).p).norm(), 1e-3);
}

// 1 → 0 → 1 during a jerk-limited move: it halts on the path (velocity 0,
// pose fixed), resumes, ends at the target; the acceleration never steps (per
// period it changes by at most the path jerk's share, 2000 m/s³ × 1 ms, and
// the ramps' P'·s̈·T on top).
TEST_F(CellTargetTest, OverrideZeroHaltsOnThePathAndResumes) {
  const Vec3 a(0, 0, -0.85), b(0.1, 0.05, -0.9);
  TargetConfig cfg = config();
  cfg.override_ramp = 0.06;  // the move lasts ~0.2 s: a ramp that ends well inside it
  CellTarget t(setup.robot, cfg, a);
  ASSERT_TRUE(t.submit(part(a, b, 1, Profile::JerkLimited)));
  Vec3 last_a = Vec3::Zero();
  double worst_step = 0, h = 0;
  bool reached = false;
  Vec3 halted = Vec3::Constant(NAN);
  for (int k = 0; k < 20000 && !reached; ++k, h += T) {
    if (k == 40) t.set_override(0.0);
    if (k == 1200) t.set_override(1.0);
    t.advance(h);
    for (int e = 0; e < t.events(); ++e) reached = reached || t.event(e).kind == EventKind::Done;
    t.clear_events();
    const TrajectoryPoint p = t.sample(h);
    EXPECT_LT(off_line(p.p, a, b), 1e-9);
    if (k == 1000) halted = p.p;
    if (k > 900 && k < 1200) {
      EXPECT_LT(p.v.norm(), 1e-12);
    }
    if (k >= 1000 && k < 1200) {
      EXPECT_LT((p.p - halted).norm(), 1e-12);
    }
    if (k > 0 && k != 1) worst_step = std::max(worst_step, (p.a - last_a).norm());
    last_a = p.a;
  }
  EXPECT_TRUE(reached);
  EXPECT_GT((halted - a).norm(), 1e-4);  // it had moved, and halted short of b
  EXPECT_GT((b - halted).norm(), 1e-4);
  // The bound: d/dt (P''s² + P's') = P'''s³ + 3P''sṡ + P's̈, with P''' the
  // plan's own per-period step at override 1, and a rest-to-rest quintic over
  // d (|ṡ| ≤ 15/8 / d, |s̈| ≤ 10/√3 / d²). A ramp linear in s (a step in ṡ)
  // would step the acceleration by |P'|/d ≈ 15 m/s² here.
  MovePlanOptions o = options();
  o.profile = Profile::JerkLimited;
  const MovePlan plan = plan_moves(setup.robot, a, {Move{b, 0, 0, 0}}, o);
  double plan_step = 0, vmax = 0, amax = 0;
  for (double t = T; t <= plan.duration(); t += T) {
    const TrajectoryPoint p0 = plan.sample(t - T), p1 = plan.sample(t);
    plan_step = std::max(plan_step, (p1.a - p0.a).norm());
    vmax = std::max(vmax, p1.v.norm());
    amax = std::max(amax, p1.a.norm());
  }
  const double d = cfg.override_ramp;
  const double bound = plan_step + T * (3 * amax * 1.875 / d + vmax * 5.7735 / (d * d));
  EXPECT_LT(worst_step, 1.1 * bound) << "plan step " << plan_step << ", vmax " << vmax << ", amax " << amax;
  EXPECT_LT(bound, 0.5 * vmax / d);  // the bound is tight enough to catch a step in ṡ
}

// A measured platform that lags its reference: the job is done, and the next
// one starts, only once the platform is within in_position of the end (or
// settle_timeout after the reference got there).
TEST_F(CellTargetTest, AJobEndsInPosition) {
  const Vec3 a(0, 0, -0.85), b(0.05, 0, -0.85), c(0.05, 0.04, -0.85);
  TargetConfig cfg = config();
  cfg.in_position = 5e-5;
  cfg.settle_timeout = 0.2;
  CellTarget t(setup.robot, cfg, a);
  ASSERT_TRUE(t.submit(part(a, b, 1)));
  ASSERT_TRUE(t.submit(part(b, c, 2)));
  Vec3 measured = a;
  double h = 0, ref_at_b = -1, done1 = -1, start2 = -1, done2 = -1;
  for (int k = 0; k < 5000 && done2 < 0; ++k, h += T) {
    t.set_clock(h, static_cast<std::int64_t>(h * 1e9));
    t.set_measured(measured, true);
    t.advance(h);
    for (int e = 0; e < t.events(); ++e) {
      const CellEvent& ev = t.event(e);
      if (ev.kind == EventKind::Done && ev.job == 1) done1 = h;
      if (ev.kind == EventKind::Started && ev.job == 2) start2 = h;
      if (ev.kind == EventKind::Done && ev.job == 2) done2 = h;
    }
    t.clear_events();
    const Vec3 ref = t.sample(h).p;
    if (ref_at_b < 0 && (ref - b).norm() < 1e-12) ref_at_b = h;
    measured += (ref - measured) * (T / 0.02);  // a first-order lag of 20 ms
    if (k > 0 && done2 < 0) {
      ASSERT_TRUE(start2 < 0 || done1 >= 0) << "job 2 started before job 1 was done";
    }
  }
  ASSERT_GT(ref_at_b, 0);
  ASSERT_GT(done2, 0);
  // A 20 ms lag: in position some lags after the reference, before the timeout.
  EXPECT_GT(done1 - ref_at_b, 0.02);
  EXPECT_LT(done1 - ref_at_b, cfg.settle_timeout);
  EXPECT_LE(start2, done1 + 2 * T);
  EXPECT_GE(start2, done1);
  // A platform that never arrives: done at the timeout.
  CellTarget stuck(setup.robot, cfg, a);
  ASSERT_TRUE(stuck.submit(part(a, b, 3)));
  double end = -1, reached_ref = -1;
  for (int k = 0; k < 5000 && end < 0; ++k, h += T) {
    stuck.set_clock(h, static_cast<std::int64_t>(h * 1e9));
    stuck.set_measured(a, true);
    stuck.advance(h);
    for (int e = 0; e < stuck.events(); ++e)
      if (stuck.event(e).kind == EventKind::Done) end = h;
    stuck.clear_events();
    if (reached_ref < 0 && (stuck.sample(h).p - b).norm() < 1e-12) reached_ref = h;
  }
  ASSERT_GT(end, 0);
  EXPECT_NEAR(end - reached_ref, cfg.settle_timeout, 3 * T);
}

TEST_F(CellTargetTest, StopHaltsOnThePathAndDropsTheQueue) {
  const Vec3 a(0, 0, -0.85), b(0.1, 0, -0.85), c(0.1, 0.1, -0.85);
  TargetConfig cfg = config();
  cfg.stop_ramp = 0.05;
  CellTarget t(setup.robot, cfg, a);
  ASSERT_TRUE(t.submit(part(a, b, 1, Profile::JerkLimited)));
  ASSERT_TRUE(t.submit(part(b, c, 2)));
  double h = 0;
  for (int k = 0; k < 40; ++k, h += T) t.advance(h), t.clear_events();
  ASSERT_TRUE(t.running());
  t.stop(1);
  int stopped = 0, cancelled = 0;
  for (int k = 0; k < 1000 && !t.idle(); ++k, h += T) {
    t.advance(h);
    for (int e = 0; e < t.events(); ++e)
      if (t.event(e).kind == EventKind::Done) (t.event(e).outcome == Outcome::Stopped ? stopped : cancelled) += 1;
    t.clear_events();
    EXPECT_LT(off_line(t.sample(h).p, a, b), 1e-9);
  }
  EXPECT_TRUE(t.idle());
  EXPECT_EQ(stopped, 1);
  EXPECT_EQ(cancelled, 1);
  const Vec3 rest = t.rest();
  EXPECT_GT((rest - a).norm(), 1e-4);
  EXPECT_GT((b - rest).norm(), 1e-3);
  for (int k = 0; k < 100; ++k, h += T) t.advance(h);
  EXPECT_LT((t.sample(h).p - rest).norm(), 1e-15);
  EXPECT_EQ(t.sample(h).v.norm(), 0.0);
}

TEST_F(CellTargetTest, JogFollowsTheVelocityAndStopsAtTheDeadMan) {
  const Vec3 a(0, 0, -0.85);
  CellTarget t(setup.robot, config(), a);
  double h = 0;
  std::int64_t now = 0;
  t.set_clock(0, now);
  t.advance(h);
  t.jog(Vec3(0.2, 0, 0), 300'000'000);  // the dead-man at 0.3 s
  for (int k = 0; k < 700; ++k) {
    h += T;
    now += 1'000'000;
    t.set_clock(h, now);
    t.advance(h);
    if (k == 250) {
      EXPECT_NEAR(t.sample(h).v.x(), 0.2, 1e-9);
    }
  }
  EXPECT_FALSE(t.jogging());  // at rest after the dead-man
  const Vec3 p = t.rest();
  EXPECT_GT(p.x(), 0.2 * 0.3 - 0.02);
  EXPECT_LT(p.x(), 0.2 * 0.3 + 0.03);
  EXPECT_NEAR(p.y(), 0, 1e-12);
}

TEST_F(CellTargetTest, JogStopsInsideTheWorkspace) {
  const Vec3 a(0, 0, -0.85);
  CellTarget t(setup.robot, config(), a);
  double h = 0;
  std::int64_t now = 0;
  t.advance(h);
  Data d;
  for (int k = 0; k < 20000; ++k) {
    h += T;
    now += 1'000'000;
    t.set_clock(h, now);
    t.jog(Vec3(0, 0, -0.25), now + 200'000'000);  // down, renewed: toward the end of travel
    t.advance(h);
    ASSERT_EQ(inverse_kinematics(setup.robot, d, t.sample(h).p), Status::Ok) << "left the workspace at " << h;
  }
  EXPECT_LT(t.sample(h).v.norm(), 1e-9);  // it stands at the boundary while still commanded
  EXPECT_LT(t.sample(h).p.z(), -0.86);    // after moving down a fair way
}

}  // namespace
