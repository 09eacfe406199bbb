// One control cycle of `lindelta_ctrl run`: read TPDOs, observe (health,
// measured state, following error), let the Lifecycle decide, compute and
// write RPDOs and SYNC, push the record. noexcept, allocation-free, lock-free;
// all the set-up (master configured, motion planned and checked) happens
// before. The drives' CiA 402 goals come from the Lifecycle only.
//
// Timing: the TPDO read in cycle k was sampled by the drives at SYNC k−1, one
// period T earlier. The record of cycle k therefore describes that instant:
// its t and reference are those at t_k − T, beside the measured positions;
// the measured torque is the drive's mean over [t_k − 2T, t_k − T], so the
// model torque beside it is taken at t_k − 1.5T; tau_cmd is what cycle k
// commands for [t_k, t_k + T].
// CSP drives interpolate to their target over one period, so cycle k sends the
// reference at t_k + T.
#pragma once
#include <array>
#include <cstdint>
#include <limits>

#include "lindelta/canopen/master.hpp"
#include "lindelta/config/controller_config.hpp"
#include "lindelta/control/control_law.hpp"
#include "lindelta/control/following_error.hpp"
#include "lindelta/model/robot.hpp"
#include "lindelta/run/lifecycle.hpp"
#include "lindelta/run/record.hpp"
#include "lindelta/trajectory/motion.hpp"
#include "lindelta/trajectory/torque_sample.hpp"

namespace lindelta::run {

struct CycleState {
  bool all_enabled = false;
  bool all_disabled = false;  // every drive with its power stage off (Switch on disabled .. Switched on)
  bool fault = false;         // a fault was seen (drive, bus, control law, supervision)
  const char* reason = "";    // the first fault's cause, in words
  bool feedback = false;      // every drive has sent a TPDO
  LifecycleState lifecycle = LifecycleState::Unconfigured;  // after this cycle
};

// What the loop adds to a cycle besides the bus.
struct CycleInput {
  can::Nanos now{0};         // bus time
  double t = 0;              // motion time of this cycle
  std::int64_t latency_ns = 0;
  int signal = 0;            // operator stop: the first signal's number (or -1), 0 none
  int signals = 0;           // stop requests so far
  bool motion_done = false;  // the motion and its dwell are over
  Event fault;               // a fault found outside the cycle (the simulated robot, the logger)
};

// The part of the motion time the record calls Path; before it Approach, after
// it Stop up to the trajectory's duration, then Halt.
struct PathSpan {
  double begin = 0, end = std::numeric_limits<double>::infinity();
};

// The first problem the master reports, as a lifecycle event (cause None if healthy).
Event health_event(const canopen::Master& master) noexcept;

class CycleController {
 public:
  // `lifecycle` (not owned) decides every drive's goal each cycle.
  CycleController(const Robot& model, const ControllerConfig& cfg, canopen::Master& master, RecordLogger* logger,
                  Lifecycle& lifecycle);

  // Follows `motion` (not owned; any Trajectory: a planned Motion, a move
  // list, a stream of moves); holds its start before t = 0 and its end after.
  void set_motion(const Trajectory* motion, PathSpan span = {}) noexcept;
  // A planned Motion: its path is the record's Path phase.
  void set_motion(const Motion* motion) noexcept;

  const CycleState& step(const CycleInput& in) noexcept;
  // One cycle at bus time `now`; `t` is the motion time of this cycle.
  const CycleState& step(can::Nanos now, double t, std::int64_t latency_ns) noexcept {
    CycleInput in;
    in.now = now;
    in.t = t;
    in.latency_ns = latency_ns;
    return step(in);
  }

  const CycleState& state() const noexcept { return st_; }
  Lifecycle& lifecycle() noexcept { return lc_; }
  const Lifecycle& lifecycle() const noexcept { return lc_; }
  Vec3 measured_position() const noexcept;  // slider positions from the last TPDOs
  const Vec3& velocity_estimate() const noexcept { return estimator_.velocity(); }
  std::uint64_t cycles() const noexcept { return cycle_; }
  Phase part() const noexcept { return part_; }  // the last record's phase
  std::uint64_t clamped_cycles() const noexcept { return clamped_; }
  // Torque limit per axis: min(axis max_torque, limits.max_torque).
  const Vec3& torque_limit() const noexcept { return tau_max_; }

 private:
  void seen(Event& ev, Cause cause, int node, const char* text) noexcept;  // keeps the first
  bool evaluate_at(double t, TorqueSample& out) noexcept;
  void check_workspace(const CycleRecord& rec, Event& ev) noexcept;
  void supervise(CycleRecord& rec, bool all_fresh, Event& ev) noexcept;
  void command(CycleRecord& rec, double t, Event& ev) noexcept;

  const Robot& robot_;
  const ControllerConfig& cfg_;
  canopen::Master& master_;
  RecordLogger* logger_;
  Lifecycle& lc_;
  const Trajectory* motion_ = nullptr;
  double path_begin_ = 0, path_end_ = 0, t_end_ = 0;
  CycleState st_;
  double period_;
  Vec3 tau_max_;
  Data ref_data_, meas_data_;
  VelocityEstimator estimator_;
  FollowingErrorMonitor following_;
  bool estimator_ready_ = false;
  std::uint64_t cycle_ = 0, clamped_ = 0;
  TorqueSample target_;  // this cycle's command (CSP: the reference at t + T, CST: at t)
  bool target_ok_ = false;
  Phase part_ = Phase::Hold;
  char reason_[192] = {};
  char text_[192] = {};
};

}  // namespace lindelta::run
