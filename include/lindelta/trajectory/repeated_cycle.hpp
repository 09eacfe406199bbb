// A job that repeats one planned cycle — N pick-and-place cycles, or any
// list of moves that ends where it starts — planned once and streamed: a
// lead-in (to where the cycle starts; none if the job starts there), then the
// cycle `count` times. Each instance lasts `period`: the cycle, then at rest
// up to a whole number of control periods, so that a run sampling every
// 1/rate meets every instance at the same phases as the first; the planner's
// check of the first then holds for all, and the motion check checks one
// (Trajectory::repetition). Memory and planning time do not grow with
// `count`. Parts are the lead-in's and the cycle's moves, the same in every
// instance (a run's report per part sums over the instances);
// repetition_at(t) says which instance t is in. Sampling is noexcept and
// allocation-free.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lindelta/trajectory/moves.hpp"

namespace lindelta {

class RepeatedCycle final : public Trajectory {
 public:
  // lead_in may be null; the first instance starts at `lead` ≥ its duration
  // (at rest at its end in between); count ≥ 1; period ≥ the cycle's
  // duration. Parts are named "lead-in: move 1 (…)" and "cycle: move 2 (…)"
  // unless `lead_names`, `cycle_names` (one per move) say what the moves do.
  // Throws std::invalid_argument.
  RepeatedCycle(std::shared_ptr<const MovePlan> lead_in, double lead, std::shared_ptr<const MovePlan> cycle, long count,
                double period, std::string name = "cycle", std::vector<std::string> lead_names = {},
                std::vector<std::string> cycle_names = {});

  double duration() const noexcept override { return lead_ + static_cast<double>(count_) * period_; }
  TrajectoryPoint sample(double t) const noexcept override;
  std::optional<double> payload() const noexcept override { return cycle_->payload(); }
  std::string_view name() const noexcept override { return name_; }
  // "cycle 17 of 1000: move 3 (to [0.15, 0, -0.98])", "to the start: move 1 (to ...)".
  std::string part(double t) const override;
  // The lead-in's moves, then the cycle's.
  int parts() const noexcept override { return lead_parts_ + cycle_->parts(); }
  int part_at(double t) const noexcept override;
  std::string part_name(int index) const override;
  Repetition repetition() const noexcept override { return {lead_, period_, count_}; }
  long repetition_at(double t) const noexcept override;

  const MovePlan* lead_in() const noexcept { return lead_in_.get(); }
  const MovePlan& cycle() const noexcept { return *cycle_; }
  long count() const noexcept { return count_; }
  double period() const noexcept { return period_; }
  double lead_duration() const noexcept { return lead_; }  // whole control periods too

 private:
  std::shared_ptr<const MovePlan> lead_in_, cycle_;
  long count_;
  double period_, lead_ = 0;
  int lead_parts_ = 0;
  std::string name_;
  std::vector<std::string> names_;  // per part
};

// A duration rounded up to a whole number of periods 1/rate (within 1e-9 of one: that one).
double whole_periods(double duration, double rate) noexcept;

// The cycle of `pp` (cycles ignored) planned once, repeated pp.cycles times,
// from rest at `start` (first to the pick point if it is elsewhere), each
// instance padded at rest to whole periods of 1 / options.check_rate. The
// names say what each move does ("cycle: rise from the pick point (to …)").
// Throws MoveError naming the pick or place point the robot cannot take, or
// the move of the cycle that cannot be planned.
RepeatedCycle plan_pick_place(const Robot& robot, const Vec3& start, const PickPlace& pp,
                              const MovePlanOptions& options, std::optional<double> payload = std::nullopt);

}  // namespace lindelta
