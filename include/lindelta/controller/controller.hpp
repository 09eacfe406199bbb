// The controller core: the CANopen master, the lifecycle and the control law
// of one linear delta, driven by the caller's own fixed-rate loop.
//
//   Controller c(robot, bus, master_config, cycle_config, make_law(...));
//   c.configure();                 // set-up: blocks, may throw BringUpError
//   c.follow(&trajectory);         // or a live Target (MoveStream, a jog)
//   c.enable();                    // a request: advances over the next cycles
//   loop at cycle_rate:  c.read(now); c.update(now); c.write(now);
//   c.release();                   // leave the bus, after the loop
//
// Per cycle, three calls, each noexcept, allocation-free and lock-free, like
// ros2_control's SystemInterface::read/write around the controller update:
//   read(now)    the drives' TPDOs, heartbeats, EMCY → feedback, health, the
//                velocity estimate;
//   update(now)  the target sampled at the motion time, the measured state
//                checked (workspace, speed, following error), the lifecycle's
//                decision (docs/architecture.md: the stop sequence), the
//                control law;
//   write(now)   every RPDO, then one SYNC.
// Requests (enable, disable, stop, reset, home, follow, set_payload) are called
// from the loop's thread between cycles and take effect in the next update().
//
// Timing: the TPDO read in cycle k was sampled by the drives at SYNC k−1, one
// period T earlier. The record of cycle k describes that instant: its t and
// reference are those at t_k − T, beside the measured positions; the measured
// torque is the drive's mean over [t_k − 2T, t_k − T], so the model torque
// beside it is taken at t_k − 1.5T. The law commands for t_k + lead()·T.
#pragma once
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>

#include "lindelta/canopen/master.hpp"
#include "lindelta/control/following_error.hpp"
#include "lindelta/control/velocity_estimator.hpp"
#include "lindelta/controller/control_law.hpp"
#include "lindelta/controller/cycle_config.hpp"
#include "lindelta/controller/cycle_record.hpp"
#include "lindelta/controller/homing_record.hpp"
#include "lindelta/controller/lifecycle.hpp"
#include "lindelta/controller/target.hpp"
#include "lindelta/model/robot.hpp"
#include "lindelta/trajectory/motion.hpp"

namespace lindelta::controller {

// The part of the motion time the record calls Path; before it Approach,
// after it Stop up to the trajectory's duration, then Halt.
struct PathSpan {
  double begin = 0, end = std::numeric_limits<double>::infinity();
};

// After each cycle: what the caller's loop usually wants to know.
struct CycleState {
  bool all_enabled = false;   // every drive in Operation enabled
  bool all_disabled = false;  // every drive with its power stage off (Switch on disabled .. Switched on)
  bool fault = false;         // a fault was seen (drive, bus, law, supervision) since configure() or reset()
  const char* reason = "";    // the first fault's cause, in words
  bool feedback = false;      // every drive has sent a TPDO
  LifecycleState lifecycle = LifecycleState::Unconfigured;
};

// The law of a drive mode: CspFeedforward, or CstComputedTorque with `gains`.
std::unique_ptr<ControlLaw> make_law(DriveMode mode, const ControlGains& gains);

class Controller {
 public:
  // Set-up (allocates, throws std::invalid_argument naming a bad field). The
  // robot is copied: the payload is the controller's state (set_payload).
  // law->mode() must be master.mode.
  Controller(const Robot& robot, can::Bus& bus, const canopen::MasterConfig& master, const CycleConfig& cycle,
             std::unique_ptr<ControlLaw> law);
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  // --- set-up, off the cycle (blocks; throws canopen::BringUpError naming the node) ---
  // NMT, SDO configuration, PDOs, heartbeats, mode, operational; then the
  // lifecycle is Configured and the cycle may run.
  void configure();
  // Blocking waits of configure() give up once *flag is true (BringUpError Cancelled).
  void set_cancel(const std::atomic<bool>* flag) noexcept { master_.set_cancel(flag); }
  // Leaves the bus (after the loop; every exit path): NMT pre-operational, 0x1016 restored.
  canopen::ReleaseResult release() { return master_.release(); }

  // --- requests, between cycles (noexcept; false: not allowed now) ---
  // Configured (feedback settled) → Ready → Enabling → Moving: every drive to
  // Operation enabled holding where it stands, then the target is followed.
  // Refused (refusal() says why) while an axis with an incremental encoder is
  // not referenced, or a homing has not given the run's mode back.
  bool enable() noexcept;
  // Configured (feedback settled) → Homing → Configured: the axes with an
  // incremental encoder (or those in `axes`) find their reference by CiA 402
  // homing (docs/homing.md, lifecycle.hpp), and are left referenced, at rest,
  // powered off, in the run's mode; the measured platform position is then
  // checked against the workspace before anything else may move. A fault or a
  // signal meanwhile is the same stop as a run's. False (refusal()) if not now.
  bool home() noexcept;
  bool home(const std::array<bool, kAxes>& axes) noexcept;
  // The node id of the first axis with an incremental encoder that is not
  // referenced (0: every axis is).
  int unreferenced() const noexcept;
  // Why the last enable() or home() was refused ("" if it was not).
  const char* refusal() const noexcept { return refusal_; }
  const HomingRecord& homing_record() const noexcept { return homing_; }
  // Moving: hold the target's pose (its end) to a confirmed standstill, then
  // power off (Released). The end of a job.
  bool disable() noexcept;
  // An operator's stop (e.g. a signal's number; -1: not a signal): quick stop
  // in any state, to standstill and power off. Further stops are counted, not obeyed.
  void stop(int signal = -1) noexcept;
  // A fault found outside the cycle (a simulated plant, a logger that cannot
  // write): quick stop, as a drive fault would. The first one is kept.
  void fault(const Event& why) noexcept;
  // Before any drive was enabled: end the run here (→ Aborted), e.g. because
  // planning failed or the start pose is refused. False once enabling began.
  bool abort(const Event& why, int signal = 0) noexcept { return lc_.abort(why, bus_.now(), signal); }
  // In a final state (Released, Faulted, Aborted): reset the drives' faults (a
  // rising edge of bit 7 each) and, once none is in fault, back to Configured.
  bool reset() noexcept;
  // What to follow (not owned); its motion time restarts at −start_hold: the
  // start is held enabled that long first. A Motion's path is the record's Path.
  void follow(const Trajectory* target, PathSpan span = {}) noexcept;
  void follow(const Motion* motion) noexcept;
  void follow(Target* live, PathSpan span = {}) noexcept;
  // [kg] the payload the feedforward assumes from the next cycle on (at the
  // grasp of a pick-and-place, say). False for a negative or non-finite mass.
  bool set_payload(double kg) noexcept;

  // --- the cycle (noexcept, allocation-free, lock-free) ---
  void read(can::Nanos now) noexcept;
  void update(can::Nanos now) noexcept;
  void write(can::Nanos now) noexcept;

  // --- what the cycle saw ---
  const CycleState& cycle_state() const noexcept { return st_; }
  LifecycleState state() const noexcept { return lc_.state(); }
  const Lifecycle& lifecycle() const noexcept { return lc_; }
  const CycleRecord& record() const noexcept { return rec_; }  // this cycle's row (after update)
  const canopen::Master& master() const noexcept { return master_; }
  canopen::Master& master() noexcept { return master_; }
  const Robot& robot() const noexcept { return robot_; }
  const ControlLaw& law() const noexcept { return *law_; }
  const CycleConfig& config() const noexcept { return cfg_; }
  double period() const noexcept { return period_; }
  // The motion time of the next command [s] (<0 while the start is held).
  double motion_time() const noexcept { return static_cast<double>(k_) * period_; }
  bool following() const noexcept { return lc_.following() && target_ != nullptr; }
  Vec3 measured_position() const noexcept;  // slider positions from the last TPDOs
  const Vec3& velocity_estimate() const noexcept { return estimator_.velocity(); }
  std::uint64_t cycles() const noexcept { return cycle_; }
  std::uint64_t clamped_cycles() const noexcept { return clamped_; }
  const Vec3& torque_limit() const noexcept { return cfg_.torque_limit; }
  double payload() const noexcept { return robot_.m_load; }

 private:
  void seen(Event& ev, Cause cause, int node, const char* text) noexcept;  // keeps the first
  void observe(Event& ev) noexcept;
  bool evaluate_at(double t, TorqueSample& out) noexcept;
  void check_workspace(Event& ev) noexcept;
  void check_speed(Event& ev) noexcept;
  void supervise(Event& ev) noexcept;
  void command(Event& ev) noexcept;
  void apply(const Decision& dec) noexcept;
  void step_reset() noexcept;
  void summarize() noexcept;
  // controller_homing.cpp
  void observe_homing() noexcept;
  void supervise_homing(Event& ev) noexcept;
  void after_homing_decision(const Decision& dec, LifecycleState before) noexcept;
  void log_homing(HomingEventKind k, int node = 0) noexcept;
  bool references_usable() const noexcept;
  Segment segment_at(double t) const noexcept;

  Robot robot_;
  CycleConfig cfg_;
  std::unique_ptr<ControlLaw> law_;
  can::Bus& bus_;
  canopen::Master master_;
  Lifecycle lc_;
  double period_;
  const Trajectory* target_ = nullptr;
  Target* live_ = nullptr;
  double path_begin_ = 0, path_end_ = 0, t_end_ = 0;
  std::int64_t k_ = 0;  // motion time k·T of this cycle's command
  // Requests, consumed by update().
  bool disable_req_ = false, reset_req_ = false;
  int stop_signal_ = 0, stops_ = 0;
  Event external_{};
  char external_text_[160] = {};
  // The cycle's own state.
  CycleState st_;
  CycleRecord rec_;
  Observation obs_;
  Data ref_data_, meas_data_, law_data_;
  VelocityEstimator estimator_;
  FollowingErrorMonitor following_;
  bool estimator_ready_ = false, all_fresh_ = false;
  std::uint64_t cycle_ = 0, clamped_ = 0;
  LawOutput out_;
  bool out_ok_ = false;
  char reason_[256] = {};
  char text_[256] = {};
  // Homing.
  HomingRecord homing_;
  char refusal_[320] = {};
  HomingStep last_step_ = HomingStep::Preparing;
  std::array<canopen::HomingPhase, kAxes> last_phase_{};
  std::array<double, kAxes> travel_{}, last_d_{};
  std::array<int, kAxes> fast_{};
  bool just_homed_ = false, check_logged_ = true;
};

// The first problem the master reports, as a lifecycle event (cause None if healthy).
Event health_event(const canopen::Master& master) noexcept;

}  // namespace lindelta::controller
