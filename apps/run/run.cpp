#include "lindelta/run/run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <thread>

#include "runner.hpp"
#include "lindelta/can/socketcan_bus.hpp"
#include "lindelta/control/gains.hpp"
#include "lindelta/control/motion_check.hpp"
#include "lindelta/controller/controller.hpp"
#include "lindelta/io/write_error.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/rt/realtime.hpp"
#include "lindelta/run/torque_stats.hpp"
#include "lindelta/trajectory/paper_trajectory.hpp"
#include "lindelta/trajectory/payload.hpp"
#include "run_loop.hpp"

namespace lindelta::run {

using controller::Controller;
using controller::Event;
using controller::Outcome;

const char* to_string(RunStep s) noexcept {
  switch (s) {
    case RunStep::BringUp: return "bring-up";
    case RunStep::Start: return "start";
    case RunStep::ReadingStart: return "reading the start position";
    case RunStep::Planning: return "planning";
    case RunStep::Lifecycle: return "lifecycle";
    case RunStep::Homing: return "homing";
  }
  return "?";
}

namespace {

// Rows the ring holds before the logger thread must have written them: 32 s at 1 kHz.
constexpr std::size_t kRingCapacity = 1u << 15;
// SCHED_FIFO priority of the control thread (when permitted).
constexpr int kRealtimePriority = 80;
// How often an unpaced run (virtual time: no cycle needed) looks at the planner and the signals.
constexpr auto kPlanPoll = std::chrono::milliseconds(1);
constexpr const char* kOperatorBeforeMotion = "stopped by the operator before motion";

// 512 B, 1.5 kB, 551 kB, 2.0 GB: three figures at most, never "0 kB" for a slow log.
std::string bytes_text(double b) {
  const char* unit[] = {"B", "kB", "MB", "GB", "TB"};
  int u = 0;
  for (; u < 4 && b >= 999.5; ++u) b /= 1000;
  return b >= 99.5 || u == 0 ? fmt::format("{:.0f} {}", b, unit[u]) : fmt::format("{:.{}f} {}", b, b >= 9.95 ? 1 : 2, unit[u]);
}

StatusError usage(const std::string& what) { return StatusError(ExitStatus::Usage, what); }

}  // namespace

namespace detail {

Choice choose(const Setup& setup, const RunOptions& opt) {
  Choice c{opt.job ? nullptr : opt.path, EffectivePayload{setup.robot.m_load, "robot.payload"}, setup.config, -1};
  if (!c.path && !opt.job) {
    const auto named = paper_trajectory(opt.trajectory);
    if (!named) throw usage(fmt::format("unknown trajectory '{}' (known: spiral, load-x, load-y)", opt.trajectory));
    SpiralPath p = *named;
    if (opt.duration >= 0) p.T = opt.duration;
    c.path = std::make_shared<const SpiralPath>(p);
  }
  if (c.path) c.payload = effective_payload(opt.payload, *c.path, setup.robot.m_load);
  else if (opt.payload) c.payload = EffectivePayload{*opt.payload, "--payload"};
  else if (opt.job->payload) c.payload = EffectivePayload{*opt.job->payload, "the job's"};
  for (const double v : {opt.duration, opt.dwell})
    if (!std::isfinite(v) || v > 86400)
      throw usage(fmt::format("duration or dwell {:.6g} s: must be finite and at most 86400 s", v));
  // A simulated machine of its own carries the payload given or named by the
  // path; the model's robot.payload is the model's belief, not the machine's.
  if (c.cfg.sim.machine && std::string_view(c.payload.source) != "robot.payload") c.cfg.sim.machine->m_load = c.payload.kg;
  if (opt.mode) c.cfg.mode = *opt.mode;
  if (c.cfg.mode == DriveMode::Cst)  // --mode cst over a CSP config: the gains are checked here
    if (const int i = gains_too_fast_for(c.cfg.gains, c.cfg.cycle_rate); i >= 0)
      throw ConfigError(c.cfg.config_path, 0, "controller.gains",
                        "in CST (--mode cst): " + gains_rate_problem(c.cfg.gains, i, c.cfg.cycle_rate));
  c.duration = opt.duration >= 0 ? opt.duration : c.path ? c.path->duration() : -1.0;
  return c;
}

Runner::Runner(const Setup& setup, const RunOptions& opt)
    : opt_(opt), robot_(setup.robot), choice_(choose(setup, opt)), period_(1.0 / choice_.cfg.cycle_rate) {
  robot_.m_load = choice_.payload.kg;
  std::filesystem::create_directories(opt.out_dir);
  open_bus();
  const ControllerConfig& cfg = choice_.cfg;
  try {
    ctl_ = std::make_unique<Controller>(robot_, *bus_, master_config(cfg), cycle_config(cfg),
                                        controller::make_law(cfg.mode, cfg.gains));
  } catch (const std::invalid_argument& e) {
    throw ConfigError(cfg.config_path, 0, "controller", e.what());
  }
  // Every blocking wait of the bring-up ends within 10 ms of bus time of a signal.
  if (opt.stop) ctl_->set_cancel(&opt.stop->flag);
  t0_ = bus_->now();
  start_report();
}

// The bus: simulated drives and robot, or a SocketCAN interface; optionally logged.
void Runner::open_bus() {
  const ControllerConfig& cfg = choice_.cfg;
  if (opt_.bus == "sim") {
    try {
      rig_ = std::make_unique<sim::Rig>(robot_, cfg.sim, cfg.axis, opt_.sim.start);
    } catch (const std::invalid_argument& e) {
      throw usage(e.what());
    }
    if (opt_.sim.sdo_delay > 0) rig_->slow_setup(opt_.sim.sdo_delay, opt_.pace);
  } else {
    if (opt_.sim.sdo_delay > 0) throw usage("sim_sdo_delay is only for the simulated bus");
    try {
      socket_ = std::make_unique<can::SocketCanBus>(opt_.bus);
    } catch (const std::exception& e) {
      throw StatusError(ExitStatus::Bus, e.what());
    }
  }
  bus_ = rig_ ? &rig_->master_bus() : socket_.get();
  if (!opt_.bus_log.empty()) {  // the simulated bus's lines in its virtual time, SocketCAN's in wall-clock time
    bus_log_ = std::make_unique<BusLogFile>(*bus_, opt_.bus_log, rig_ ? "sim" : opt_.bus.c_str(), !rig_);
    bus_ = &bus_log_->bus();
  }
}

void Runner::start_report() {
  RunReport& rep = res_.report;
  const ControllerConfig& cfg = choice_.cfg;
  rep.trajectory = opt_.job ? opt_.job->name : opt_.path ? std::string(choice_.path->name()) : opt_.trajectory;
  rep.mode = to_string(cfg.mode);
  rep.bus = opt_.bus;
  rep.bus_log = opt_.bus_log;
  rep.rate = cfg.cycle_rate;
  rep.payload_kg = choice_.payload.kg;
  rep.payload_source = choice_.payload.source;
  rep.record = opt_.record.describe();
  say(fmt::format("payload: {} kg ({})", choice_.payload.kg, choice_.payload.source));
  const canopen::BusBudget& b = ctl_->master().budget();
  rep.bus_budget = fmt::format("{} frames, {} bits nominal / {} worst per cycle = {:.1f} % / {:.1f} % of {} bit/s at {} Hz",
                               b.frames, b.bits_nominal, b.bits_worst, 100 * b.load_nominal, 100 * b.load_worst,
                               cfg.bus.bitrate, cfg.cycle_rate);
  say("bus budget: " + rep.bus_budget);
  if (!b.fits())
    throw ConfigError(cfg.config_path, 0, "bus",
                      fmt::format("bus budget exceeded: worst case {:.1f} % of the bus (> 100 %): lower the cycle rate "
                                  "or the PDO sizes", 100 * b.load_worst));
  if (b.load_worst > 0.9) say(fmt::format("warning: worst-case bus load {:.1f} % is above 90 %", 100 * b.load_worst));
}

// Ends a run before any drive was enabled.
bool Runner::abort(Cause cause, int node, const std::string& text) {
  detail_ = text;
  ctl_->abort(Event{cause, node, text.c_str()}, cause == Cause::Operator ? signal() : 0);
  return false;
}

// NMT reset, boot-up, SDO configuration, NMT start: blocking, cancelled by a signal.
bool Runner::bring_up() {
  enter(RunStep::BringUp);
  if (signal()) return abort(Cause::Operator, 0, kOperatorBeforeMotion);
  try {
    say(fmt::format("bring-up: resetting and configuring {} drives", ctl_->master().size()));
    ctl_->configure();
  } catch (const canopen::BringUpError& e) {
    if (signal()) return abort(Cause::Operator, 0, kOperatorBeforeMotion);
    return abort(Cause::BringUp, e.node(), e.what());
  }
  enter(RunStep::Start);
  if (signal()) return abort(Cause::Operator, 0, kOperatorBeforeMotion);
  say(fmt::format("{} drives configured ({}), operational", ctl_->master().size(), res_.report.mode));
  logger_ = std::make_unique<RecordLogger>(opt_.out_dir + "/run.csv", kRingCapacity, opt_.hooks.keep_rows, opt_.record);
  if (opt_.realtime) {
    const rt::RealtimeReport rr = rt::make_thread_realtime(kRealtimePriority);
    res_.report.realtime = fmt::format("memory {}, {}", rr.memory_locked ? "locked" : "not locked",
                                       rr.fifo ? fmt::format("SCHED_FIFO {}", rr.priority) : std::string("normal scheduling"));
    for (const auto& w : rr.warnings) say("warning: " + w);
  } else {
    res_.report.realtime = "not requested";
  }
  loop_ = std::make_unique<detail::Loop>(opt_, *ctl_, *bus_, rig_.get(), logger_.get(), bus_log_.get());
  return true;
}

// Exchanges PDOs with the drives disabled until every position is fresh; refuses
// to move from a state that is outside travel or where FK fails.
bool Runner::read_start(Vec3& P0) {
  enter(RunStep::ReadingStart);
  if (!settle() || !referenced()) return false;
  const Vec3 d0 = ctl_->measured_position();
  Data data;
  const Status fk = joint_state(robot_, data, d0, Vec3::Zero());
  if (fk != Status::Ok)
    return abort(Cause::Refused, node_of(data.chain),
                 fmt::format("actual slider positions ({:.4f}, {:.4f}, {:.4f}) m: {}{}", d0[0], d0[1], d0[2],
                             to_string(fk), data.chain >= 0 ? fmt::format(" (chain {})", data.chain + 1) : ""));
  P0 = data.P;
  say(fmt::format("robot at ({:.4f}, {:.4f}, {:.4f}) m", P0.x(), P0.y(), P0.z()));
  return true;
}

// Plans and checks the whole motion on a worker thread; meanwhile a paced run
// keeps cycling (heartbeat, PDOs, health), so a fault or a signal ends it.
bool Runner::plan(const Vec3& P0) {
  enter(RunStep::Planning);
  const ControllerConfig& cfg = choice_.cfg;
  MotionLimits limits = cfg.limits;
  limits.max_torque = ctl_->torque_limit();
  detail::BackgroundPlan job([&, limits](const PlanCancel& cancel) {
    // The user's job is planned from where the robot stands.
    const std::shared_ptr<const Trajectory> path = opt_.job ? opt_.job->plan(robot_, P0) : choice_.path;
    return plan_motion(robot_, P0, path, opt_.job ? -1.0 : choice_.duration, cfg.cycle_rate, limits, cancel);
  });
  if (!await_plan(job)) return false;
  if (signal()) return abort(Cause::Operator, 0, kOperatorBeforeMotion);
  announce_motion();
  return true;
}

bool Runner::await_plan(detail::BackgroundPlan& job) {
  while (!job.done() && !ctl_->lifecycle().finished()) {
    if (opt_.pace) {
      loop_->cycle(false);
    } else {
      if (signal()) abort(Cause::Operator, 0, kOperatorBeforeMotion);
      std::this_thread::sleep_for(kPlanPoll);
    }
  }
  if (ctl_->lifecycle().finished()) {
    job.cancel();
    return false;
  }
  try {
    motion_ = job.take();
  } catch (const MotionError& e) {
    return abort(Cause::Refused, node_of(e.violation.chain), e.what());
  } catch (const PlanCancelled&) {
    return abort(Cause::Operator, 0, kOperatorBeforeMotion);
  } catch (const std::exception& e) {  // the job's own planning (MoveError: names the move and the point)
    return abort(Cause::Refused, 0, e.what());
  }
  return true;
}

void Runner::announce_motion() {
  say(fmt::format("motion: approach {:.3f} s, {} {:.3f} s, stop {:.3f} s", motion_->approach.T, res_.report.trajectory,
                  motion_->path_duration, motion_->stop.T));
  ctl_->follow(motion_.get());
  logger_->track_moves(static_cast<std::size_t>(std::max(0, motion_->parts())));
  for (int i = 0; i < motion_->parts(); ++i) res_.report.move_names.push_back(motion_->part_name(i));
  const RecordChoice& rc = opt_.record;
  const double rate = choice_.cfg.cycle_rate;
  const double rows_per_s = rc.kind == RecordChoice::Kind::Every ? rate / rc.every : rate;
  const double bytes_per_s = rows_per_s * static_cast<double>(RecordLogger::typical_row_bytes());
  const double seconds = motion_->t_end() + choice_.cfg.lifecycle.start_hold + opt_.dwell;
  say(fmt::format("record: {} (--record {}) grows about {}/s{}, about {} for this {:.1f} s motion", logger_->path(),
                  rc.describe(), bytes_text(bytes_per_s), rc.kind == RecordChoice::Kind::Path ? " while on the path" : "",
                  bytes_text(bytes_per_s * seconds), seconds));
}

// Enabling, moving, stopping, disabling: the lifecycle decides, the loop cycles
// until it reaches a final state (every state on the way has a timeout).
void Runner::move() {
  if (!ctl_->enable()) {
    abort(Cause::Refused, 0, "the drives are not ready to enable");
    return;
  }
  step_ = RunStep::Lifecycle;
  const double t_done = motion_->t_end() + std::max(0.0, opt_.dwell);
  LifecycleState last = LifecycleState::Ready;
  while (!ctl_->lifecycle().finished()) {
    if (ctl_->state() != last) enter(controller::to_string(last = ctl_->state()));
    loop_->cycle(ctl_->following() && ctl_->motion_time() > t_done);
  }
  enter(controller::to_string(ctl_->state()));
}

std::string Runner::seen_while() const {
  const Outcome& o = ctl_->lifecycle().outcome();
  switch (o.state) {
    case LifecycleState::Unconfigured:
    case LifecycleState::Configured:
    case LifecycleState::Ready:
      return to_string(step_ == RunStep::Lifecycle ? RunStep::Planning : step_);
    case LifecycleState::Moving:
      return fmt::format("moving ({})", controller::to_string(o.segment));
    case LifecycleState::Stopping:
      return o.moving ? "holding the final pose" : "stopping";
    default:
      return controller::to_string(o.state);
  }
}

RunResult Runner::run() {
  Vec3 P0;
  const bool homing = opt_.home || opt_.home_only;
  if (bring_up() && (!homing || home_drives()) && !opt_.home_only && read_start(P0) && plan(P0)) move();
  // A few more cycles in the final state (the goals stay): the report gets
  // each drive's state as it settled, e.g. the Fault a drive entered as the run ended.
  if (loop_) {
    const long closing = std::lround(choice_.cfg.lifecycle.settle_time / period_) + 2;
    for (long k = 0; k < closing; ++k) loop_->cycle(false);
  }
  await_boot_up();
  return finish();
}

}  // namespace detail

RunResult run(const Setup& setup, const RunOptions& opt) {
  detail::Runner r(setup, opt);
  return r.run();
}

ExitStatus exit_status(const RunResult& r) noexcept {
  if (r.completed) return ExitStatus::Ok;
  switch (r.cause) {
    case Cause::Operator: return ExitStatus::OperatorStop;
    case Cause::BringUp: return ExitStatus::Bus;
    case Cause::Logger: return ExitStatus::WriteError;
    default: break;
  }
  return r.final_state == LifecycleState::Aborted ? ExitStatus::Refused : ExitStatus::FaultStop;
}

}  // namespace lindelta::run
