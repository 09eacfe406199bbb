// One control cycle of `lindelta_ctrl run`: read TPDOs, compute, write RPDOs
// and SYNC, push the record. noexcept, allocation-free, lock-free; all the
// set-up (master configured, motion planned and checked) happens before.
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
#include "lindelta/control/control_law.hpp"
#include "lindelta/config/controller_config.hpp"
#include "lindelta/trajectory/motion.hpp"
#include "lindelta/model/robot.hpp"
#include "lindelta/run/record.hpp"
#include "lindelta/trajectory/torque_sample.hpp"

namespace lindelta::run {

// What the run asks of the drives this cycle.
enum class Command : std::uint8_t {
  Idle,       // stay disabled, just exchange PDOs (read positions)
  Enable,     // walk the drives to Operation enabled, holding position
  Move,       // follow the motion (hold its start before t = 0, its end after)
  Disable,    // back to Switch on disabled
  QuickStop,  // CiA 402 quick stop on every drive
};

struct CycleState {
  bool all_enabled = false;
  bool all_disabled = false;  // Switch on disabled (or not yet enabled)
  bool all_stopped = false;   // each drive quick-stopped, disabled or in fault
  bool fault = false;         // a drive, the bus or the control law failed
  const char* reason = "";    // the first fault's cause (static text)
  bool feedback = false;      // every drive has sent a TPDO
};

// The part of the motion time the record calls Path; before it Approach, after
// it Stop up to the trajectory's duration, then Halt.
struct PathSpan {
  double begin = 0, end = std::numeric_limits<double>::infinity();
};

class CycleController {
 public:
  CycleController(const Robot& model, const ControllerConfig& cfg, canopen::Master& master,
                  RecordLogger* logger);

  // Follows `motion` (not owned; any Trajectory: a planned Motion, a move
  // list, a stream of moves); holds its start before t = 0 and its end after.
  void set_motion(const Trajectory* motion, PathSpan span = {}) noexcept;
  // A planned Motion: its path is the record's Path phase.
  void set_motion(const Motion* motion) noexcept;
  void command(Command c) noexcept { cmd_ = c; }
  Command current_command() const noexcept { return cmd_; }

  // One cycle at bus time `now`; `t` is the motion time of this cycle.
  const CycleState& step(can::Nanos now, double t, std::int64_t latency_ns) noexcept;

  const CycleState& state() const noexcept { return st_; }
  Vec3 measured_position() const noexcept;  // slider positions from the last TPDOs
  std::uint64_t cycles() const noexcept { return cycle_; }
  std::uint64_t clamped_cycles() const noexcept { return clamped_; }
  // Torque limit per axis: min(axis max_torque, limits.max_torque).
  const Vec3& torque_limit() const noexcept { return tau_max_; }

 private:
  void fault(const char* reason) noexcept;
  bool evaluate_at(double t, TorqueSample& out) noexcept;

  const Robot& robot_;
  const ControllerConfig& cfg_;
  canopen::Master& master_;
  RecordLogger* logger_;
  const Trajectory* motion_ = nullptr;
  double path_begin_ = 0, path_end_ = 0, t_end_ = 0;
  Command cmd_ = Command::Idle;
  CycleState st_;
  double period_;
  Vec3 tau_max_;
  Data ref_data_, meas_data_;
  VelocityEstimator estimator_;
  bool estimator_ready_ = false;
  std::uint64_t cycle_ = 0, clamped_ = 0;
  char reason_[192] = {};
};

}  // namespace lindelta::run
