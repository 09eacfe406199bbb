// Streamed targets: moves planned while the loop runs. A planner thread
// (not real-time: plan_moves allocates and throws) submits each planned move;
// the cycle takes them through a lock-free queue and follows them one after
// the other. Each move starts at rest where the previous one ends, so the
// hand-over is seamless (p, v, a continuous); when the queue runs dry the
// robot holds the last pose, and the next move starts from there in the cycle
// it arrives. Finished moves go back through a second queue and are freed on
// the planner's thread: the cycle allocates, frees, locks and throws nothing.
//
// The cycle's side is this object as a live Target (Controller::follow): the
// controller calls advance() once per cycle before it samples.
#pragma once
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>

#include "lindelta/controller/target.hpp"
#include "lindelta/rt/spsc_ring.hpp"

namespace lindelta::controller {

class MoveStream final : public Target {
 public:
  // Holds `hold` (the robot's pose, at rest) until the first move; at most
  // `capacity` moves wait in the queue.
  explicit MoveStream(const Vec3& hold, std::size_t capacity = 32);
  ~MoveStream() override;  // frees every move still held (neither thread may use it then)
  MoveStream(const MoveStream&) = delete;
  MoveStream& operator=(const MoveStream&) = delete;

  // --- planner thread ---
  // Queues `move`; false (and `move` untouched) if the queue is full. Throws
  // std::invalid_argument unless it starts at rest at end_pose() and ends at
  // rest. Frees the moves the cycle has finished with first.
  bool submit(std::unique_ptr<const Trajectory>& move);
  // Where the last submitted move ends: the start of the next one.
  const Vec3& end_pose() const noexcept { return end_pose_; }
  void collect() noexcept;  // frees finished moves now

  // --- cycle thread: noexcept, allocation-free, lock-free ---
  // Before sampling up to `horizon` (the latest time this cycle samples, e.g.
  // t + T for a CSP target): ends the move under way once it is over and
  // starts the next queued one, at the instant the previous ended or, if the
  // queue ran dry meanwhile, at the last horizon (everything sampled before
  // it held the pose the new move starts at).
  void advance(double horizon) noexcept override;
  double duration() const noexcept override { return std::numeric_limits<double>::infinity(); }
  TrajectoryPoint sample(double t) const noexcept override;
  std::string_view name() const noexcept override { return "stream"; }
  bool holding() const noexcept { return holding_; }  // no move under way (at the last advance)

  // Counters, readable from any thread.
  std::uint64_t started() const noexcept { return started_.load(std::memory_order_acquire); }
  std::uint64_t finished() const noexcept { return finished_.load(std::memory_order_acquire); }
  std::uint64_t submitted() const noexcept { return submitted_; }  // planner thread

 private:
  rt::SpscRing<const Trajectory*> queue_, done_;
  Vec3 hold_;
  Vec3 end_pose_;
  // Cycle side.
  const Trajectory* cur_ = nullptr;
  const Trajectory* prev_ = nullptr;
  double cur_t0_ = 0, prev_t0_ = 0;
  double last_horizon_ = -std::numeric_limits<double>::infinity();
  bool cur_finished_ = false, holding_ = true;
  std::atomic<std::uint64_t> started_{0}, finished_{0};
  std::uint64_t submitted_ = 0;
};

}  // namespace lindelta::controller
