// A job of N identical cycles planned once and streamed: the same motion as
// the cycles planned one after another, parts and memory bounded by the
// cycle, every instance on the same sample phases as the first (so the
// motion check checks one for all, and still catches what one does wrong).
#include <gtest/gtest.h>

#include <atomic>

#include "lindelta/control/motion_check.hpp"
#include "lindelta/trajectory/repeated_cycle.hpp"

using namespace lindelta;

namespace {

const Vec3 kPick(-0.1525, 0, -0.98), kPlace(0.1525, 0, -0.98), kElsewhere(0, 0, -0.9);

PickPlace standard(int cycles) {
  PickPlace pp;
  pp.pick = kPick;
  pp.place = kPlace;
  pp.cycles = cycles;
  return pp;
}

TEST(RepeatedCycle, IsTheCyclesPlannedOneAfterAnotherEachHeldToWholeMilliseconds) {
  const Robot robot = reference_robot();
  MovePlanOptions opt;
  const RepeatedCycle job = plan_pick_place(robot, kElsewhere, standard(1000), opt, 0.1);
  ASSERT_NE(job.lead_in(), nullptr);
  EXPECT_EQ(job.count(), 1000);
  EXPECT_EQ(job.cycle().segments().size(), 2u);  // one cycle's two rest-to-rest paths, whatever the count
  EXPECT_EQ(job.parts(), 7);                      // to the pick point, then the cycle's six moves
  const double ms = 1e-3;
  EXPECT_NEAR(job.period() / ms, std::round(job.period() / ms), 1e-9);
  EXPECT_NEAR(job.lead_duration() / ms, std::round(job.lead_duration() / ms), 1e-9);
  EXPECT_GE(job.period(), job.cycle().duration());
  EXPECT_LT(job.period(), job.cycle().duration() + ms);
  EXPECT_NEAR(job.duration(), job.lead_duration() + 1000 * job.period(), 1e-9);
  // Independently: the same moves written out for three cycles, each
  // cycle's last dwell lengthened by the padding, planned as one list.
  const double pad = job.period() - job.cycle().duration();
  std::vector<Move> moves{{kPick, 0, job.lead_duration() - job.lead_in()->duration(), 0}};
  for (int c = 0; c < 3; ++c) {
    std::vector<Move> one = pick_place_moves(standard(1));
    one.back().dwell += pad;
    moves.insert(moves.end(), one.begin(), one.end());
  }
  const MovePlan three = plan_moves(robot, kElsewhere, moves, opt, 0.1);
  for (double t = 0; t < three.duration(); t += 0.0071) {
    const TrajectoryPoint a = three.sample(t), b = job.sample(t);
    EXPECT_LT((a.p - b.p).norm(), 1e-9) << "t " << t;
    EXPECT_LT((a.v - b.v).norm(), 1e-6) << "t " << t;
  }
  // Instance 738 is instance 1, shifted.
  for (double t = 0; t < job.period(); t += 0.0137) {
    const double t1 = job.lead_duration() + t, t738 = t1 + 737 * job.period();
    EXPECT_LT((job.sample(t1).p - job.sample(t738).p).norm(), 1e-9);
    EXPECT_EQ(job.part_at(t1), job.part_at(t738));
    EXPECT_EQ(job.repetition_at(t738), 737);
  }
  const double mid = job.lead_duration() + 737.5 * job.period();
  EXPECT_EQ(job.part(mid).substr(0, 18), "cycle 738 of 1000:") << job.part(mid);
  EXPECT_EQ(job.part_name(0).substr(0, 17), "to the pick point");
  EXPECT_EQ(job.part_name(2).substr(0, 29), "cycle: over to the place poin");
  const TrajectoryPoint end = job.sample(job.duration());
  EXPECT_LT((end.p - kPick).norm(), 1e-9);
  EXPECT_LT(end.v.norm(), 1e-12);
  EXPECT_EQ(*job.payload(), 0.1);
}

// Counts the samples a checker takes.
class Counted final : public Trajectory {
 public:
  explicit Counted(const Trajectory& t) : t_(t) {}
  double duration() const noexcept override { return t_.duration(); }
  TrajectoryPoint sample(double t) const noexcept override {
    ++samples;
    return t_.sample(t);
  }
  std::string part(double t) const override { return t_.part(t); }
  Repetition repetition() const noexcept override { return t_.repetition(); }
  mutable std::atomic<long> samples{0};

 private:
  const Trajectory& t_;
};

TEST(RepeatedCycle, TheMotionCheckChecksOneInstanceForAll) {
  const Robot robot = reference_robot();
  MovePlanOptions opt;
  const RepeatedCycle job = plan_pick_place(robot, kPick, standard(100000), opt);
  const Counted counted(job);
  EXPECT_FALSE(check_motion(robot, counted, 1000.0, opt.limits));
  EXPECT_LT(counted.samples, 2 * static_cast<long>(job.period() * 1000) + 10);
  // Through plan_motion, as a run plans it: the same.
  const Motion m = plan_motion(robot, kElsewhere, job, -1, 1000.0, opt.limits);
  EXPECT_NEAR(m.path_duration, 100000 * job.period(), 1e-6);
  EXPECT_EQ(m.repetition().count, 100000);
  EXPECT_EQ(m.parts(), 6);
  // At a rate the period is not whole in, every sample is its own: all are checked.
  const RepeatedCycle few = plan_pick_place(robot, kPick, standard(5), opt);
  const Counted all(few);
  EXPECT_FALSE(check_motion(robot, all, 999.7, opt.limits));
  EXPECT_GT(all.samples, static_cast<long>(few.duration() * 999.7) - 2);
}

TEST(RepeatedCycle, AViolationInTheCycleIsFoundAndNamedWithItsInstance) {
  const Robot robot = reference_robot();
  MovePlanOptions opt;
  const RepeatedCycle job = plan_pick_place(robot, kPick, standard(50000), opt);
  MotionLimits tighter = opt.limits;
  tighter.max_velocity = 0.9;  // the cycle uses 1 m/s
  const std::optional<MotionViolation> v = check_motion(robot, job, 1000.0, tighter);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->kind, LimitKind::Velocity);
  EXPECT_LT(v->t, job.period());
  EXPECT_EQ(v->segment.substr(0, 19), "cycle 1 of 50000: c") << v->segment;
}

TEST(PickPlace, StackingOnTheSameSpotPlansWithAStopAtTheTop) {
  const Robot robot = reference_robot();
  PickPlace pp;
  pp.pick = Vec3(0, 0, -0.98);
  pp.place = Vec3(0, 0, -1.0);
  for (Profile profile : {Profile::TimeOptimal, Profile::JerkLimited}) {
    MovePlanOptions opt;
    opt.profile = profile;
    const RepeatedCycle job = plan_pick_place(robot, pp.pick, pp, opt, 0.1);
    EXPECT_EQ(job.cycle().segments().size(), 4u);  // up and down again, twice: a stop at each top
    const MoveSpan& top = job.cycle().spans()[0];
    EXPECT_LT(job.sample(top.arrive).v.norm(), 1e-9);
    EXPECT_LT((job.sample(top.arrive).p - Vec3(0, 0, -0.955)).norm(), 1e-9);
    EXPECT_LT((job.sample(job.cycle().spans()[2].arrive).p - pp.place).norm(), 1e-9);
    EXPECT_FALSE(check_motion(robot, job, 1000.0, opt.limits)) << to_string(profile);
  }
}

TEST(PickPlace, APointOutOfReachIsNamedAsTheUserGaveIt) {
  PickPlace pp = standard(10);
  pp.place = Vec3(0.6, 0, -0.98);
  try {
    plan_pick_place(reference_robot(), kPick, pp, MovePlanOptions{});
    FAIL() << "an unreachable place point was planned";
  } catch (const MoveError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("pick-and-place: the place point (0.6, 0, -0.98) m: unreachable", 0), 0u)
        << e.what();
    EXPECT_EQ(e.point, pp.place);
    EXPECT_EQ(e.kind, LimitKind::Model);
  }
}

}  // namespace
