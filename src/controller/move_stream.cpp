#include "lindelta/controller/move_stream.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lindelta::controller {

// The done queue can hold every move that can be in flight between two
// submits (the waiting ones, the current and the previous): it never refuses.
MoveStream::MoveStream(const Vec3& hold, std::size_t capacity)
    : queue_(capacity), done_(capacity + 4), hold_(hold), end_pose_(hold) {
  if (!hold.allFinite()) throw std::invalid_argument("MoveStream: hold pose is not finite");
}

MoveStream::~MoveStream() {
  collect();
  const Trajectory* p = nullptr;
  while (queue_.try_pop(p)) delete p;
  delete cur_;
  delete prev_;
}

void MoveStream::collect() noexcept {
  const Trajectory* p = nullptr;
  while (done_.try_pop(p)) delete p;
}

bool MoveStream::submit(std::unique_ptr<const Trajectory>& move) {
  if (!move) throw std::invalid_argument("MoveStream::submit: no move");
  const TrajectoryPoint a = move->sample(0.0), b = move->sample(move->duration());
  if (!std::isfinite(move->duration()))
    throw std::invalid_argument("MoveStream::submit: a streamed move must have a finite duration");
  if ((a.p - end_pose_).norm() > 1e-9 || a.v.norm() > 1e-9)
    throw std::invalid_argument("MoveStream::submit: a move must start at rest where the previous one ends");
  if (b.v.norm() > 1e-9) throw std::invalid_argument("MoveStream::submit: a streamed move must end at rest");
  collect();
  if (!queue_.try_push(move.get())) return false;
  end_pose_ = b.p;
  static_cast<void>(move.release());
  ++submitted_;
  return true;
}

void MoveStream::advance(double horizon) noexcept {
  for (;;) {
    const double cur_end = cur_ ? cur_t0_ + cur_->duration() : -std::numeric_limits<double>::infinity();
    if (cur_ && horizon < cur_end) break;  // under way
    if (cur_ && !cur_finished_) {
      cur_finished_ = true;
      finished_.fetch_add(1, std::memory_order_release);
    }
    const Trajectory* next = nullptr;
    if (!queue_.try_pop(next)) break;  // dry: hold
    // Everything up to last_horizon_ has been sampled already (holding).
    double t0 = std::max(cur_end, last_horizon_);
    if (!std::isfinite(t0)) t0 = horizon;
    if (prev_ && !done_.try_push(prev_)) delete prev_;  // cannot happen (capacity), never leaks
    prev_ = cur_;
    prev_t0_ = cur_t0_;
    cur_ = next;
    cur_t0_ = t0;
    cur_finished_ = false;
    started_.fetch_add(1, std::memory_order_release);
  }
  holding_ = !cur_ || cur_finished_;
  last_horizon_ = horizon;
}

TrajectoryPoint MoveStream::sample(double t) const noexcept {
  TrajectoryPoint pt;
  if (cur_ && (t >= cur_t0_ || !prev_ || t < prev_t0_)) {
    pt = cur_->sample(t - cur_t0_);
  } else if (prev_) {
    pt = prev_->sample(t - prev_t0_);
  } else {
    pt.p = hold_;
  }
  pt.t = t;
  return pt;
}

}  // namespace lindelta::controller
