#include "lindelta/run/run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <thread>

#include "background_plan.hpp"
#include "lindelta/can/socketcan_bus.hpp"
#include "lindelta/control/gains.hpp"
#include "lindelta/control/motion_check.hpp"
#include "lindelta/io/write_error.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/rt/realtime.hpp"
#include "lindelta/run/cycle.hpp"
#include "lindelta/run/torque_stats.hpp"
#include "lindelta/trajectory/paper_trajectory.hpp"
#include "lindelta/trajectory/payload.hpp"
#include "run_loop.hpp"

namespace lindelta::run {

namespace {

// Rows the ring holds before the logger thread must have written them: 32 s at 1 kHz.
constexpr std::size_t kRingCapacity = 1u << 15;
// SCHED_FIFO priority of the control thread (when permitted).
constexpr int kRealtimePriority = 80;
// How often an unpaced run (virtual time: no cycle needed) looks at the planner and the signals.
constexpr auto kPlanPoll = std::chrono::milliseconds(1);

const char* mode_name(DriveMode m) { return m == DriveMode::Csp ? "csp" : "cst"; }

bool is_fault(Cause c) { return c != Cause::None && c != Cause::Completed && c != Cause::Operator; }

// 512 B, 1.5 kB, 551 kB, 2.0 GB: three figures at most, never "0 kB" for a slow log.
std::string bytes_text(double b) {
  const char* unit[] = {"B", "kB", "MB", "GB", "TB"};
  int u = 0;
  for (; u < 4 && b >= 999.5; ++u) b /= 1000;
  return b >= 99.5 || u == 0 ? fmt::format("{:.0f} {}", b, unit[u]) : fmt::format("{:.{}f} {}", b, b >= 9.95 ? 1 : 2, unit[u]);
}

// One run, phase by phase; each phase returns false once the run is over.
class Runner {
 public:
  Runner(const Setup& setup, const RunOptions& opt);
  RunResult run();

 private:
  void say(const std::string& s) const {
    if (opt_.info) opt_.info(s);
  }
  void enter(const std::string& stage) {
    stage_ = stage;
    if (opt_.on_phase) opt_.on_phase(stage);
  }
  int signal() const { return opt_.stop ? opt_.stop->signal.load() : 0; }
  bool abort(Cause cause, int node, const std::string& text);
  bool bring_up();
  bool read_start(Vec3& P0);
  bool plan(const Vec3& P0);
  void move();
  RunResult finish();
  std::string phase_words() const;

  const RunOptions& opt_;
  Robot robot_;
  ControllerConfig cfg_;
  std::shared_ptr<const Trajectory> path_;
  double period_, duration_;
  RunResult res_;
  std::string stage_ = "bring-up", detail_;
  std::unique_ptr<SimRig> rig_;
  std::unique_ptr<can::SocketCanBus> socket_;
  std::unique_ptr<BusLogFile> bus_log_;  // outlives the master, which talks through it
  can::Bus* bus_ = nullptr;
  std::unique_ptr<canopen::Master> master_;
  std::unique_ptr<Lifecycle> lc_;
  std::unique_ptr<RecordLogger> logger_;
  std::unique_ptr<CycleController> ctl_;
  std::unique_ptr<detail::Loop> loop_;
  std::unique_ptr<Motion> motion_;
  can::Nanos t0_{0};
  double t_last_ = 0;  // the motion time of the last cycle
};

Runner::Runner(const Setup& setup, const RunOptions& opt) : opt_(opt), robot_(setup.robot), cfg_(setup.config) {
  path_ = opt.job ? nullptr : opt.path;
  if (!path_ && !opt.job) {
    const auto named = paper_trajectory(opt.trajectory);
    if (!named) throw std::invalid_argument(fmt::format("unknown trajectory '{}' (known: spiral, load-x, load-y)", opt.trajectory));
    SpiralPath p = *named;
    if (opt.duration >= 0) p.T = opt.duration;
    path_ = std::make_shared<const SpiralPath>(p);
  }
  EffectivePayload payload{robot_.m_load, "robot.payload"};
  if (path_)
    payload = effective_payload(opt.payload, *path_, robot_.m_load);
  else if (opt.payload)
    payload = EffectivePayload{*opt.payload, "--payload"};
  else if (opt.job->payload)
    payload = EffectivePayload{*opt.job->payload, "the job's"};
  robot_.m_load = payload.kg;
  for (const double v : {opt.duration, opt.dwell})
    if (!std::isfinite(v) || v > 86400)
      throw std::invalid_argument(fmt::format("duration or dwell {:.6g} s: must be finite and at most 86400 s", v));
  // A simulated machine of its own carries the payload given or named by the
  // path; the model's robot.payload is the model's belief, not the machine's.
  if (cfg_.sim.machine && std::string_view(payload.source) != "robot.payload") cfg_.sim.machine->m_load = payload.kg;
  if (opt.mode) cfg_.mode = *opt.mode;
  if (cfg_.mode == DriveMode::Cst)  // --mode cst over a CSP config: the gains are checked here
    if (const int i = gains_too_fast_for(cfg_.gains, cfg_.cycle_rate); i >= 0)
      throw ConfigError(cfg_.config_path, 0, "controller.gains",
                        "in CST (--mode cst): " + gains_rate_problem(cfg_.gains, i, cfg_.cycle_rate));
  period_ = 1.0 / cfg_.cycle_rate;
  duration_ = opt.duration >= 0 ? opt.duration : path_ ? path_->duration() : -1.0;
  std::filesystem::create_directories(opt.out_dir);
  RunReport& rep = res_.report;
  rep.trajectory = opt.job ? opt.job->name : opt.path ? std::string(path_->name()) : opt.trajectory;
  rep.mode = mode_name(cfg_.mode);
  rep.bus = opt.bus;
  rep.rate = cfg_.cycle_rate;
  rep.payload_kg = payload.kg;
  rep.payload_source = payload.source;
  rep.record = opt.record.describe();
  say(fmt::format("payload: {} kg ({})", payload.kg, payload.source));

  // The bus: simulated drives and robot, or a SocketCAN interface.
  if (opt.bus == "sim") {
    rig_ = std::make_unique<SimRig>(robot_, cfg_, opt.sim_start);
    if (opt.sim_sdo_delay > 0) rig_->slow_setup(opt.sim_sdo_delay, opt.pace);
  } else {
    if (opt.sim_sdo_delay > 0) throw std::invalid_argument("sim_sdo_delay is only for the simulated bus");
    socket_ = std::make_unique<can::SocketCanBus>(opt.bus);
  }
  bus_ = rig_ ? &rig_->master_bus() : socket_.get();
  if (!opt.bus_log.empty()) {  // the simulated bus's lines in its virtual time, SocketCAN's in wall-clock time
    bus_log_ = std::make_unique<BusLogFile>(*bus_, opt.bus_log, rig_ ? "sim" : opt.bus.c_str(), !rig_);
    bus_ = &bus_log_->bus();
    rep.bus_log = opt.bus_log;
  }
  master_ = std::make_unique<canopen::Master>(*bus_, master_config(cfg_));
  // Every blocking wait of the bring-up ends within 10 ms of bus time of a signal.
  if (opt.stop) master_->set_cancel(&opt.stop->flag);
  std::array<int, 3> nodes{};
  for (std::size_t i = 0; i < 3; ++i) nodes[i] = master_->drive(i).node();
  lc_ = std::make_unique<Lifecycle>(cfg_.lifecycle, period_, nodes);
  t0_ = bus_->now();

  const canopen::BusBudget& b = master_->budget();
  rep.bus_budget = fmt::format("{} frames, {} bits nominal / {} worst per cycle = {:.1f} % / {:.1f} % of {} bit/s at {} Hz",
                               b.frames, b.bits_nominal, b.bits_worst, 100 * b.load_nominal, 100 * b.load_worst,
                               cfg_.bus.bitrate, cfg_.cycle_rate);
  say("bus budget: " + rep.bus_budget);
  if (!b.fits())
    throw std::runtime_error(fmt::format("bus budget exceeded: worst case {:.1f} % of the bus (> 100 %): lower the cycle rate or the PDO sizes",
                                         100 * b.load_worst));
  if (b.load_worst > 0.9) say(fmt::format("warning: worst-case bus load {:.1f} % is above 90 %", 100 * b.load_worst));
}

// Ends a run before any drive was enabled.
bool Runner::abort(Cause cause, int node, const std::string& text) {
  detail_ = text;
  lc_->abort(Event{cause, node, text.c_str()}, bus_->now(), cause == Cause::Operator ? signal() : 0);
  return false;
}

// NMT reset, boot-up, SDO configuration, NMT start: blocking, cancelled by a signal.
bool Runner::bring_up() {
  enter("bring-up");
  if (signal()) return abort(Cause::Operator, 0, "stopped by the operator before motion");
  try {
    say(fmt::format("bring-up: resetting and configuring {} drives", master_->size()));
    master_->configure();
    enter("start");
    master_->start();
  } catch (const std::exception& e) {
    if (signal()) return abort(Cause::Operator, 0, "stopped by the operator before motion");
    return abort(Cause::BringUp, 0, e.what());
  }
  if (signal()) return abort(Cause::Operator, 0, "stopped by the operator before motion");
  say(fmt::format("{} drives configured ({}), operational", master_->size(), res_.report.mode));
  lc_->configured(bus_->now());

  logger_ = std::make_unique<RecordLogger>(opt_.out_dir + "/run.csv", kRingCapacity, opt_.keep_rows, opt_.record);
  if (opt_.realtime) {
    const rt::RealtimeReport rr = rt::make_thread_realtime(kRealtimePriority);
    res_.report.realtime = fmt::format("memory {}, {}", rr.memory_locked ? "locked" : "not locked",
                                       rr.fifo ? fmt::format("SCHED_FIFO {}", rr.priority) : std::string("normal scheduling"));
    for (const auto& w : rr.warnings) say("warning: " + w);
  } else {
    res_.report.realtime = "not requested";
  }
  ctl_ = std::make_unique<CycleController>(robot_, cfg_, *master_, logger_.get(), *lc_);
  loop_ = std::make_unique<detail::Loop>(opt_, *ctl_, *bus_, rig_.get(), period_, bus_log_.get());
  return true;
}

// Exchanges PDOs with the drives disabled until every position is fresh; refuses
// to move from a state that is outside travel or where FK fails.
bool Runner::read_start(Vec3& P0) {
  enter("reading the start position");
  while (!lc_->settled() && !lc_->finished()) loop_->cycle(0.0, false);
  if (lc_->finished()) return false;
  const Vec3 d0 = ctl_->measured_position();
  Data data;
  const Status fk = joint_state(robot_, data, d0, Vec3::Zero());
  if (fk != Status::Ok) {
    const int chain = data.chain;
    return abort(Cause::Refused, chain >= 0 ? master_->drive(static_cast<std::size_t>(chain)).node() : 0,
                 fmt::format("actual slider positions ({:.4f}, {:.4f}, {:.4f}) m: {}{}", d0[0], d0[1], d0[2],
                             to_string(fk), chain >= 0 ? fmt::format(" (chain {})", chain + 1) : ""));
  }
  P0 = data.P;
  say(fmt::format("robot at ({:.4f}, {:.4f}, {:.4f}) m", P0.x(), P0.y(), P0.z()));
  return true;
}

// Plans and checks the whole motion on a worker thread; meanwhile a paced run
// keeps cycling (heartbeat, PDOs, health), so a fault or a signal ends it.
bool Runner::plan(const Vec3& P0) {
  enter("planning");
  MotionLimits limits = cfg_.limits;
  limits.max_torque = ctl_->torque_limit();
  detail::BackgroundPlan job([&, limits](const PlanCancel& cancel) {
    // The user's job is planned from where the robot stands.
    const std::shared_ptr<const Trajectory> path = opt_.job ? opt_.job->plan(robot_, P0) : path_;
    return plan_motion(robot_, P0, path, opt_.job ? -1.0 : duration_, cfg_.cycle_rate, limits, cancel);
  });
  while (!job.done() && !lc_->finished()) {
    if (opt_.pace) {
      loop_->cycle(0.0, false);
    } else {
      if (signal()) abort(Cause::Operator, 0, "stopped by the operator before motion");
      std::this_thread::sleep_for(kPlanPoll);
    }
  }
  if (lc_->finished()) {
    job.cancel();
    return false;
  }
  try {
    motion_ = job.take();
  } catch (const MotionError& e) {
    return abort(Cause::Refused, e.violation.chain >= 0 ? master_->drive(static_cast<std::size_t>(e.violation.chain)).node() : 0,
                 e.what());
  } catch (const PlanCancelled&) {
    return abort(Cause::Operator, 0, "stopped by the operator before motion");
  } catch (const std::exception& e) {  // the job's own planning (MoveError: names the move and the point)
    return abort(Cause::Refused, 0, e.what());
  }
  if (signal()) return abort(Cause::Operator, 0, "stopped by the operator before motion");
  say(fmt::format("motion: approach {:.3f} s, {} {:.3f} s, stop {:.3f} s", motion_->approach.T, res_.report.trajectory,
                  motion_->path_duration, motion_->stop.T));
  ctl_->set_motion(motion_.get());
  logger_->track_parts(static_cast<std::size_t>(std::max(0, motion_->parts())));
  for (int i = 0; i < motion_->parts(); ++i) res_.report.part_names.push_back(motion_->part_name(i));
  const RecordChoice& rc = opt_.record;
  const double rows_per_s = rc.kind == RecordChoice::Kind::Every ? cfg_.cycle_rate / rc.every : cfg_.cycle_rate;
  const double bytes_per_s = rows_per_s * static_cast<double>(RecordLogger::typical_row_bytes());
  const double seconds = motion_->t_end() + cfg_.lifecycle.start_hold + opt_.dwell;
  say(fmt::format("record: {} (--record {}) grows about {}/s{}, about {} for this {:.1f} s motion", logger_->path(),
                  rc.describe(), bytes_text(bytes_per_s), rc.kind == RecordChoice::Kind::Path ? " while on the path" : "",
                  bytes_text(bytes_per_s * seconds), seconds));
  return lc_->ready(bus_->now());
}

// Enabling, moving, stopping, disabling: the lifecycle decides, the loop cycles
// until it reaches a final state (every state on the way has a timeout).
void Runner::move() {
  lc_->enable(bus_->now());
  const long hold = std::lround(cfg_.lifecycle.start_hold / period_);
  const double t_done = motion_->t_end() + std::max(0.0, opt_.dwell);
  long k = -hold;  // motion time k·T: the start is held `hold` cycles first
  LifecycleState last = LifecycleState::Ready;
  while (!lc_->finished()) {
    if (lc_->state() != last) {
      last = lc_->state();
      enter(to_string(last));
    }
    const bool following = lc_->following();
    const double t = static_cast<double>(k) * period_;
    loop_->cycle(t, following && t > t_done);
    t_last_ = t;
    if (following && lc_->following()) ++k;
  }
  enter(to_string(lc_->state()));
}

std::string Runner::phase_words() const {
  const Outcome& o = lc_->outcome();
  switch (o.state) {
    case LifecycleState::Unconfigured:
    case LifecycleState::Configured:
    case LifecycleState::Ready:
      return stage_;
    case LifecycleState::Moving:
      return fmt::format("moving ({})", to_string(o.part));
    case LifecycleState::Stopping:
      return o.moving ? "holding the final pose" : "stopping";
    default:
      return to_string(o.state);
  }
}

RunResult Runner::finish() {
  const Outcome& o = lc_->outcome();
  RunReport& rep = res_.report;
  if (logger_) {
    logger_->finish();
    res_.rows = logger_->rows();
  }
  res_.final_state = lc_->state();
  for (const DriveStop& d : lc_->drives()) res_.moved = res_.moved || d.ever_enabled;
  res_.cause = o.cause;
  res_.signal = o.signal;
  const std::string phase = phase_words();
  rep.lifecycle = make_lifecycle_report(*lc_, phase, t0_);
  const bool before_motion = lc_->state() == LifecycleState::Aborted;
  const std::string text = !detail_.empty() ? detail_ : std::string(o.text);
  if (o.cause == Cause::Logger) {
    res_.error = fmt::format("run.csv not written, motion stopped: {}", logger_ ? logger_->error() : "");
  } else if (o.cause == Cause::Completed && lc_->state() == LifecycleState::Released) {
    res_.completed = true;
  } else if (o.cause == Cause::Completed) {
    res_.error = fmt::format("motion completed, but the stop did not end cleanly: {}",
                             rep.lifecycle.notes.empty() ? "see the report" : rep.lifecycle.notes.front());
  } else if (o.cause == Cause::Operator) {
    res_.error = fmt::format("stopped by the operator ({}) {}{}", signal_name(o.signal),
                             before_motion ? "before motion, during " : "while ", phase);
  } else if (before_motion && (is_fault(o.cause) && o.cause != Cause::BringUp)) {
    res_.error = fmt::format("refusing to move: {}", text);
  } else {
    res_.error = before_motion ? text : fmt::format("{}; seen while {}", text, phase);
  }
  if (logger_ && logger_->failed() && res_.completed) {  // the motion ended before the write error was seen
    res_.completed = false;
    res_.error = std::string("run.csv not written: ") + logger_->error();
  }
  rep.completed = res_.completed;
  rep.outcome = res_.completed ? "completed" : res_.error;
  if (logger_) {
    rep.path = logger_->path_stats().result();
    rep.motion = logger_->motion_stats().result();
    rep.parts.clear();
    for (const TorqueStats& ps : logger_->part_stats()) rep.parts.push_back(ps.result());
    rep.rows_written = logger_->rows_written();
    rep.rows_seen = logger_->rows_seen();
  }
  res_.status = exit_status(res_);
  if (logger_ && logger_->failed()) res_.status = ExitStatus::WriteError;
  CycleStats& cs = rep.cycles;
  if (ctl_) {
    cs.cycles = ctl_->cycles();
    cs.torque_clamped = ctl_->clamped_cycles();
  }
  if (loop_) {
    cs.latency_p50_us = loop_->latency.quantile_ns(0.5) * 1e-3;
    cs.latency_p99_us = loop_->latency.quantile_ns(0.99) * 1e-3;
    cs.latency_p999_us = loop_->latency.quantile_ns(0.999) * 1e-3;
    cs.latency_max_us = loop_->latency.max_ns() * 1e-3;
    cs.latency_mean_us = loop_->latency.mean_ns() * 1e-3;
    cs.overruns = loop_->overruns();
  }
  if (logger_) cs.ring_drops = logger_->dropped();
  const canopen::MasterStats& ms = master_->stats();
  cs.bus_tx_full = ms.tx_full;
  cs.bus_tx_errors = ms.tx_errors;
  cs.bus_rx_errors = ms.rx_errors;
  cs.bus_error_frames = ms.error_frames;
  cs.unexpected_frames = ms.unexpected;
  cs.malformed_frames = ms.malformed;
  try {
    write_report_files(rep, opt_.out_dir);
  } catch (const io::WriteError& e) {  // the drives are already stopped: say so, exit 8
    if (res_.completed) res_.error = fmt::format("report not written: {}", e.what());
    res_.completed = false;
    res_.status = ExitStatus::WriteError;
    say(fmt::format("error: report not written: {}", e.what()));
  }
  // 0x1016 put back, NMT pre-operational: on every exit path.
  const canopen::ReleaseResult rel = master_->release();
  for (const auto& e : rel.restore_failed) say(fmt::format("warning: leaving the bus: {}", e.what()));
  for (int node : rel.nmt_failed) say(fmt::format("warning: leaving the bus: node {}: NMT not sent", node));
  if (bus_log_) {  // after release(): its frames are on record too
    bus_log_->finish();
    say(fmt::format("bus log: {}: {} frames", bus_log_->path(), bus_log_->frames_written()));
    if (bus_log_->dropped())
      say(fmt::format("warning: bus log: {} frames not logged (its ring was full)", bus_log_->dropped()));
    if (bus_log_->failed()) {
      say("error: bus log not written: " + bus_log_->error());
      if (res_.completed) res_.error = "bus log not written: " + bus_log_->error();
      res_.completed = false;
      res_.status = ExitStatus::WriteError;
    }
  }
  say(fmt::format("lifecycle: {} ({})", to_string(lc_->state()), res_.completed ? "completed" : res_.error));
  return std::move(res_);
}

RunResult Runner::run() {
  Vec3 P0;
  if (bring_up() && read_start(P0) && plan(P0)) move();
  // A few more cycles in the final state (the goals stay): the report gets
  // each drive's state as it settled, e.g. the Fault a drive entered as the run ended.
  if (loop_) {
    const long closing = std::lround(cfg_.lifecycle.settle_time / period_) + 2;
    for (long k = 0; k < closing; ++k) loop_->cycle(t_last_, false);
  }
  return finish();
}

}  // namespace

RunResult run(const Setup& setup, const RunOptions& opt) {
  Runner r(setup, opt);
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
