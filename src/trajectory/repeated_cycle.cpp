#include "lindelta/trajectory/repeated_cycle.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "lindelta/trajectory/limit_check.hpp"

namespace lindelta {

double whole_periods(double duration, double rate) noexcept {
  const double n = duration * rate;
  const double whole = std::round(n);
  return (std::abs(n - whole) <= 1e-9 * std::max(1.0, n) ? whole : std::ceil(n)) / rate;
}

RepeatedCycle::RepeatedCycle(std::shared_ptr<const MovePlan> lead_in, double lead, std::shared_ptr<const MovePlan> cycle,
                             long count, double period, std::string name, std::vector<std::string> lead_names,
                             std::vector<std::string> cycle_names)
    : lead_in_(std::move(lead_in)), cycle_(std::move(cycle)), count_(count), period_(period), lead_(lead),
      name_(std::move(name)) {
  if (!cycle_) throw std::invalid_argument("RepeatedCycle: no cycle");
  if (count_ < 1) throw std::invalid_argument("RepeatedCycle: count must be >= 1");
  if (!(period_ >= cycle_->duration()) || !std::isfinite(period_))
    throw std::invalid_argument("RepeatedCycle: the period is shorter than the cycle");
  if (!(lead_ >= (lead_in_ ? lead_in_->duration() : 0.0)) || !std::isfinite(lead_))
    throw std::invalid_argument("RepeatedCycle: the lead-in lasts longer than `lead`");
  if (lead_in_) lead_parts_ = lead_in_->parts();
  const auto name_of = [](const std::vector<std::string>& given, int i, const char* prefix, const MovePlan& plan) {
    const auto k = static_cast<std::size_t>(i);
    return k < given.size() ? given[k] : std::string(prefix) + plan.part_name(i);
  };
  for (int i = 0; i < lead_parts_; ++i) names_.push_back(name_of(lead_names, i, "lead-in: ", *lead_in_));
  for (int i = 0; i < cycle_->parts(); ++i) names_.push_back(name_of(cycle_names, i, "cycle: ", *cycle_));
}

long RepeatedCycle::repetition_at(double t) const noexcept {
  if (!(t >= lead_)) return -1;
  return std::min(count_ - 1, static_cast<long>(std::floor((t - lead_) / period_)));
}

TrajectoryPoint RepeatedCycle::sample(double t) const noexcept {
  TrajectoryPoint pt;
  const long k = repetition_at(t);
  if (k < 0)
    pt = lead_in_ ? lead_in_->sample(t) : cycle_->sample(0.0);
  else
    pt = cycle_->sample(t - lead_ - static_cast<double>(k) * period_);  // after the cycle's end: at rest there
  pt.t = t;
  return pt;
}

int RepeatedCycle::part_at(double t) const noexcept {
  const long k = repetition_at(t);
  if (k < 0) return lead_in_ ? lead_in_->part_at(t) : -1;
  return lead_parts_ + cycle_->part_at(t - lead_ - static_cast<double>(k) * period_);
}

std::string RepeatedCycle::part_name(int index) const {
  return index >= 0 && index < static_cast<int>(names_.size()) ? names_[static_cast<std::size_t>(index)] : std::string();
}

std::string RepeatedCycle::part(double t) const {
  const long k = repetition_at(t);
  const std::string name = part_name(part_at(t));
  return k < 0 ? name : fmt::format("cycle {} of {}: {}", k + 1, count_, name);
}

namespace {

// What each move of the pick-and-place cycle does (pick_place_moves' order).
constexpr const char* kRoles[6] = {"rise from the pick point",  "over to the place point", "down to the place point",
                                   "rise from the place point", "back over the pick point", "down to the pick point"};

std::string role(const std::vector<Move>& moves, int k) {
  const Vec3& p = moves[static_cast<std::size_t>(k)].to;
  return fmt::format("cycle: {} (to [{:.4g}, {:.4g}, {:.4g}])", kRoles[k], p.x(), p.y(), p.z());
}

// The pick and place points and the points above them, named, before anything is planned.
void check_points(const Robot& robot, const PickPlace& pp, const MovePlanOptions& opt) {
  SampleChecker chk(robot, opt.limits, opt.check_rate);
  const Vec3 up(0, 0, pp.lift);
  const std::pair<const char*, Vec3> points[4] = {
      {"the pick point", pp.pick}, {"the place point", pp.place}, {"above the pick point", pp.pick + up},
      {"above the place point", pp.place + up}};
  for (const auto& [what, p] : points) {
    TrajectoryPoint rest;
    rest.p = p;
    if (chk.check(rest, false).kind == LimitKind::Model)
      throw MoveError(0, p, fmt::format("pick-and-place: {} ({:.4g}, {:.4g}, {:.4g}) m: {}", what, p.x(), p.y(), p.z(),
                                        chk.describe()));
  }
}

}  // namespace

RepeatedCycle plan_pick_place(const Robot& robot, const Vec3& start, const PickPlace& pp, const MovePlanOptions& opt,
                              std::optional<double> payload) {
  PickPlace one = pp;
  one.cycles = 1;
  std::vector<Move> moves;
  try {
    moves = pick_place_moves(one);
  } catch (const std::invalid_argument& e) {
    throw MoveError(0, pp.pick, fmt::format("pick-and-place: {}", e.what()));
  }
  if (pp.cycles < 1) throw MoveError(0, pp.pick, "pick-and-place: cycles must be >= 1");
  check_points(robot, pp, opt);
  std::shared_ptr<const MovePlan> lead;
  if ((start - pp.pick).norm() > 1e-9) {
    try {
      lead = std::make_shared<const MovePlan>(plan_moves(robot, start, {{pp.pick, 0, 0, 0}}, opt, payload));
    } catch (const MoveError& e) {
      throw MoveError(0, e.point, fmt::format("pick-and-place, to the pick point: {}", e.what()), e.kind);
    }
  }
  std::vector<std::string> names;
  for (int k = 0; k < 6; ++k) names.push_back(role(moves, k));
  std::shared_ptr<const MovePlan> cycle;
  try {
    cycle = std::make_shared<const MovePlan>(plan_moves(robot, pp.pick, moves, opt, payload));
  } catch (const MoveError& e) {
    // "move 2 (to [...]): ..." of moves the user never wrote: say what that move does instead.
    std::string what = e.what();
    const std::string generated = describe(moves, e.move - 1);
    if (e.move >= 1 && what.rfind(generated, 0) == 0) what = names[static_cast<std::size_t>(e.move - 1)] + what.substr(generated.size());
    throw MoveError(e.move, e.point, "pick-and-place " + what, e.kind);
  }
  // The lead-in ends at rest at the pick point: held there to whole periods,
  // every instance starts on a sample.
  const double rate = opt.check_rate;
  const double lead_time = lead ? whole_periods(lead->duration(), rate) : 0.0;
  const std::string to_pick = fmt::format("to the pick point (to [{:.4g}, {:.4g}, {:.4g}])", pp.pick.x(), pp.pick.y(),
                                          pp.pick.z());
  return RepeatedCycle(lead, lead_time, cycle, pp.cycles, whole_periods(cycle->duration(), rate), "pick-place",
                       {to_pick}, names);
}

}  // namespace lindelta
