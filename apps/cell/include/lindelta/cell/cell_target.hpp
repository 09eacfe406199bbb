// What the cell's control cycle follows: a live controller::Target made of
// the queued jobs' planned parts, run one after the other on the override's
// warp clock (warp.hpp), or a jog. The cell thread submits parts through a
// lock-free ring; the cycle (advance, sample and the command calls below)
// allocates, frees, locks and throws nothing: parts it is done with go back
// through a second ring and are freed by collect() on the cell thread.
//
// Each part starts at rest where the previous one ends. Parts are placed on
// the warp clock σ exactly where the previous ends (p, v, a continuous), or,
// when the queue ran dry, at the instant the next arrives (the robot held the
// pose it starts at). A stop ramps the override to 0: the platform stops on
// its path, the queue is dropped, and the pose it rests at is where the next
// job starts (rest(), rest_seq()).
#pragma once
#include <cstdint>
#include <limits>
#include <memory>

#include "lindelta/cell/messages.hpp"
#include "lindelta/cell/warp.hpp"
#include "lindelta/controller/target.hpp"
#include "lindelta/model/robot.hpp"
#include "lindelta/rt/spsc_ring.hpp"

namespace lindelta::cell {

struct TargetConfig {
  double period = 1e-3;        // [s] of the cycle
  double override_ramp = 0.5;  // [s] a ramp of the factor by 1 (shorter by less, at least min_ramp)
  double stop_ramp = 0.25;     // [s] a stop from factor 1
  double min_ramp = 0.05;      // [s]
  // Jog (manual mode): per-axis acceleration and jerk of the platform, and
  // the slider speed it may not exceed.
  double jog_acceleration = 3.0;  // [m/s²]
  double jog_jerk = 60.0;         // [m/s³]
  double slider_velocity = 1.0;   // [m/s] limits.velocity
  std::size_t capacity = 128;     // parts waiting in the ring
  // In position: a part's end counts once the measured platform is within
  // `in_position` of it (the next part waits for that), or `settle_timeout` after.
  double in_position = 5e-5;      // [m]
  double settle_timeout = 0.5;    // [s]
};

class CellTarget final : public controller::Target {
 public:
  CellTarget(const Robot& robot, const TargetConfig& config, const Vec3& rest);
  ~CellTarget() override;
  CellTarget(const CellTarget&) = delete;
  CellTarget& operator=(const CellTarget&) = delete;

  // --- the cell thread ---
  bool submit(const Part& part) noexcept;  // false: the ring is full (the part stays the caller's)
  void collect() noexcept;                 // frees the parts the cycle is done with

  // --- the cycle thread (noexcept, allocation-free) ---
  void set_clock(double monotonic_s, std::int64_t monotonic_ns) noexcept { now_s_ = monotonic_s, now_ns_ = monotonic_ns; }
  void set_override(double factor) noexcept;
  // The measured platform of this cycle (before advance): a part ends in position.
  // Never called (in-process tests): every part ends when its reference does.
  void set_measured(const Vec3& p, bool ok) noexcept { measured_ = p, measured_ok_ = ok, have_measured_ = true; }
  void stop(std::uint64_t epoch) noexcept;  // to rest on the path, queue dropped
  void jog(const Vec3& velocity, std::int64_t until_ns) noexcept;  // false if not idle: see jogging()
  void end_jog() noexcept { jog_until_ns_ = 0; }
  // Everything dropped with `outcome` (disable, fault); rests at `pose` from now on.
  void clear(Outcome outcome, const Vec3& pose, std::uint64_t epoch) noexcept;
  void advance(double horizon) noexcept override;
  TrajectoryPoint sample(double t) const noexcept override;
  double duration() const noexcept override;
  std::string_view name() const noexcept override { return "cell"; }
  // Events of the last advance (started, done), for the cycle to stamp and pass on.
  int events() const noexcept { return n_events_; }
  CellEvent& event(int k) noexcept { return events_[k]; }
  void clear_events() noexcept { n_events_ = 0; }

  bool idle() const noexcept { return !running_ && !jogging_ && !stopping_; }
  bool running() const noexcept { return running_; }    // a job under way
  bool jogging() const noexcept { return jogging_; }
  bool stopping() const noexcept { return stopping_; }
  double override_now() const noexcept { return warp_.s(last_h_); }
  double part_payload() const noexcept { return payload_; }  // [kg] the running part's
  std::uint64_t job() const noexcept { return running_ ? cur_.job : 0; }
  const Part& current() const noexcept { return cur_; }
  // How far along its path the running part is, [0, 1] (its warp-clock time over its duration); 0 when none.
  double progress() const noexcept;
  const Vec3& rest() const noexcept { return rest_; }
  std::uint64_t rest_seq() const noexcept { return rest_seq_; }

 private:
  struct Jog;
  void emit(EventKind kind, const Part& p, Outcome outcome, double t_start) noexcept;
  void retire(Part& p) noexcept;  // hands its motion back for freeing
  void drop_queue(Outcome outcome) noexcept;
  void advance_jobs(double horizon) noexcept;
  void finish_stop(double horizon) noexcept;
  void rest_at(const Vec3& p) noexcept;
  double ramp_time(double from, double to, double per_unit) const noexcept;
  bool settled(const Part& p) noexcept;  // the part's end reached by the measured platform

  TargetConfig cfg_;
  rt::SpscRing<Part> in_;
  rt::SpscRing<const Trajectory*> out_;
  std::unique_ptr<Jog> jog_;
  Warp warp_;
  Part cur_, prev_;            // motion == nullptr: none
  double cur_s0_ = 0, prev_s0_ = 0, cur_t_start_ = -1;
  bool cur_done_ = true, running_ = false, jogging_ = false, stopping_ = false;
  double factor_ = 1;          // the override set
  bool factor_pending_ = false;
  std::uint64_t epoch_ = 0, rest_seq_ = 0;
  Vec3 rest_;
  double payload_ = 0;
  Vec3 measured_ = Vec3::Zero();
  bool measured_ok_ = false, have_measured_ = false, settling_ = false;
  double settle_start_ = 0;
  double last_h_ = -std::numeric_limits<double>::infinity();  // the last horizon; none yet
  double now_s_ = 0;
  std::int64_t now_ns_ = 0, jog_until_ns_ = 0;
  Vec3 jog_v_ = Vec3::Zero();
  CellEvent events_[8];
  int n_events_ = 0;
};

}  // namespace lindelta::cell
