#include "lindelta/cell/cell_target.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include "jog.hpp"

namespace lindelta::cell {

namespace {
constexpr double kNever = -std::numeric_limits<double>::infinity();
}  // namespace

CellTarget::CellTarget(const Robot& robot, const TargetConfig& config, const Vec3& rest)
    : cfg_(config), in_(config.capacity), out_(config.capacity + 8), jog_(std::make_unique<Jog>(robot, config)), rest_(rest) {}

CellTarget::~CellTarget() {
  collect();
  Part p;
  while (in_.try_pop(p)) delete p.motion;
  delete cur_.motion;
  delete prev_.motion;
}

bool CellTarget::submit(const Part& part) noexcept {
  collect();
  return in_.try_push(part);
}

void CellTarget::collect() noexcept {
  const Trajectory* t = nullptr;
  while (out_.try_pop(t)) delete t;
}

void CellTarget::retire(Part& p) noexcept {
  if (p.motion && !out_.try_push(p.motion)) {
    // Cannot happen: the ring holds every part that can be in flight. Never
    // freed on the cycle: leaked and counted by the ring instead.
  }
  p.motion = nullptr;
}

void CellTarget::emit(EventKind kind, const Part& p, Outcome outcome, double t_start) noexcept {
  if (n_events_ >= static_cast<int>(std::size(events_))) return;
  CellEvent& e = events_[n_events_++];
  e = CellEvent{};
  e.kind = kind;
  e.job = p.job;
  e.job_kind = p.kind;
  e.outcome = outcome;
  e.target = p.target;
  e.t = now_s_;
  e.t_start = t_start;
}

double CellTarget::ramp_time(double from, double to, double per_unit) const noexcept {
  return std::max(cfg_.min_ramp, per_unit * std::abs(to - from));
}

void CellTarget::set_override(double factor) noexcept {
  factor_ = std::clamp(factor, 0.0, 1.0);
  factor_pending_ = true;
}

void CellTarget::stop(std::uint64_t epoch) noexcept {
  epoch_ = std::max(epoch_, epoch);
  jog_until_ns_ = 0;
  if (jogging_) return;  // the jog brakes to rest by itself
  if (!running_) {       // nothing under way: the queue goes, the pose stays
    drop_queue(Outcome::Cancelled);
    return;
  }
  stopping_ = true;
  const double t = last_h_;
  warp_.ramp_to(t, 0.0, ramp_time(warp_.s(t), 0.0, cfg_.stop_ramp));
}

void CellTarget::jog(const Vec3& velocity, std::int64_t until_ns) noexcept {
  if (running_ || stopping_) return;
  if (!jogging_) {
    jogging_ = true;
    retire(cur_);  // finished: from now on the jog, then the pose it ends at
    retire(prev_);
    jog_->start(last_h_, rest_);
  }
  jog_v_ = velocity;
  jog_until_ns_ = until_ns;
}

void CellTarget::drop_queue(Outcome outcome) noexcept {
  Part p;
  while (in_.try_pop(p)) {
    if (p.last && p.job != cur_.job) emit(EventKind::Done, p, outcome, -1);
    retire(p);
  }
}

void CellTarget::rest_at(const Vec3& p) noexcept {
  rest_ = p;
  ++rest_seq_;
}

void CellTarget::clear(Outcome outcome, const Vec3& pose, std::uint64_t epoch) noexcept {
  epoch_ = std::max(epoch_, epoch);
  if (running_) emit(EventKind::Done, cur_, outcome, cur_t_start_);
  drop_queue(outcome == Outcome::Stopped ? Outcome::Cancelled : outcome);
  retire(cur_);
  retire(prev_);
  running_ = jogging_ = stopping_ = settling_ = false;
  cur_done_ = true;
  jog_until_ns_ = 0;
  last_h_ = kNever;
  warp_ = Warp(factor_);
  rest_at(pose);
}

void CellTarget::finish_stop(double horizon) noexcept {
  const Vec3 p = sample(horizon).p;
  // Settling at its end when the stop came: that job was reached.
  if (running_) emit(EventKind::Done, cur_, settling_ && cur_.last ? Outcome::Reached : Outcome::Stopped, cur_t_start_);
  settling_ = false;
  drop_queue(Outcome::Cancelled);
  retire(cur_);
  retire(prev_);
  running_ = stopping_ = false;
  cur_done_ = true;
  warp_.reset(horizon, factor_);
  factor_pending_ = false;
  rest_at(p);
}

// The reference stands at the part's end; the part is over once the
// platform measured is there too (or the settling took too long: the job's
// `done` then shows how far off it was).
bool CellTarget::settled(const Part& p) noexcept {
  if (!have_measured_) return true;
  if (!settling_) settling_ = true, settle_start_ = now_s_;
  const Vec3 end = p.motion->sample(p.motion->duration()).p;
  const bool there = measured_ok_ && (measured_ - end).norm() <= cfg_.in_position;
  if (!there && now_s_ - settle_start_ < cfg_.settle_timeout) return false;
  settling_ = false;
  return true;
}

// Moves on to the part due at `horizon`; the first part of a job is its
// start, the end of its last part is the job reached.
void CellTarget::advance_jobs(double horizon) noexcept {
  for (;;) {
    const double cur_end = cur_.motion ? cur_s0_ + cur_.motion->duration() : kNever;
    const double sigma_h = warp_.sigma(horizon);
    if (cur_.motion && sigma_h < cur_end) break;
    if (cur_.motion && !cur_done_) {
      if (!settled(cur_)) break;
      cur_done_ = true;
      if (cur_.last) {
        emit(EventKind::Done, cur_, Outcome::Reached, cur_t_start_);
        running_ = false;
      }
    }
    if (stopping_) break;
    Part next;
    if (!in_.try_pop(next)) break;
    if (next.epoch < epoch_) {  // planned before a stop: never runs
      if (next.last) emit(EventKind::Done, next, Outcome::Cancelled, -1);
      retire(next);
      continue;
    }
    const double since = std::isfinite(last_h_) ? warp_.sigma(last_h_) : sigma_h;
    retire(prev_);
    prev_ = cur_;
    prev_s0_ = cur_s0_;
    cur_ = next;
    cur_.motion = next.motion;
    cur_s0_ = cur_end > since ? cur_end : since;
    cur_done_ = false;
    running_ = true;
    payload_ = next.payload;
    if (next.first) {
      cur_t_start_ = now_s_;
      emit(EventKind::Started, next, Outcome::Reached, now_s_);
    }
  }
}

void CellTarget::advance(double horizon) noexcept {
  if (!std::isfinite(last_h_)) {  // first cycle after a clear: the clocks start here
    warp_.reset(horizon, factor_);
    last_h_ = horizon;
  }
  if (jogging_) {
    const bool live = now_ns_ < jog_until_ns_;
    if (jog_->step(horizon, live ? jog_v_ : Vec3::Zero())) {  // at rest, no longer commanded
      jogging_ = false;
      rest_at(jog_->position());
    }
    last_h_ = horizon;
    return;
  }
  // While nothing moves a new factor applies at once (no motion, no jerk);
  // else it ramps from the last instant sampled, not more often than every min_ramp / 4.
  if (factor_pending_ && idle()) {
    warp_.reset(last_h_, factor_);
    factor_pending_ = false;
  } else if (factor_pending_ && !stopping_ && horizon - warp_.ramp_start() >= cfg_.min_ramp / 4) {
    warp_.ramp_to(last_h_, factor_, ramp_time(warp_.s(last_h_), factor_, cfg_.override_ramp));
    factor_pending_ = false;
  }
  advance_jobs(horizon);
  if (stopping_ && !warp_.ramping(horizon)) finish_stop(horizon);
  if (!running_ && cur_.motion && cur_done_) {
    // At rest at the end of the last job: that is where the next starts.
    const Vec3 end = cur_.motion->sample(cur_.motion->duration()).p;
    if ((end - rest_).squaredNorm() > 0) rest_at(end);
  }
  last_h_ = horizon;
}

TrajectoryPoint CellTarget::sample(double t) const noexcept {
  TrajectoryPoint pt;
  if (jogging_) {
    pt = jog_->sample(t);
    pt.t = t;
    return pt;
  }
  const double sigma = warp_.sigma(t), s = warp_.s(t), ds = warp_.ds(t);
  if (cur_.motion && (sigma >= cur_s0_ || !prev_.motion || sigma < prev_s0_)) {
    pt = cur_.motion->sample(sigma - cur_s0_);
  } else if (prev_.motion) {
    pt = prev_.motion->sample(sigma - prev_s0_);
  } else {
    pt.p = rest_;
  }
  pt.a = pt.a * s * s + pt.v * ds;
  pt.v *= s;
  pt.t = t;
  return pt;
}

double CellTarget::duration() const noexcept { return std::numeric_limits<double>::infinity(); }

double CellTarget::progress() const noexcept {
  if (!running_ || !cur_.motion || !std::isfinite(last_h_)) return 0.0;
  const double d = cur_.motion->duration();
  return d > 0 ? std::clamp((warp_.sigma(last_h_) - cur_s0_) / d, 0.0, 1.0) : 1.0;
}

}  // namespace lindelta::cell
