#include "lindelta/run/run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "lindelta/can/socketcan_bus.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/control/motion_check.hpp"
#include "lindelta/rt/latency_histogram.hpp"
#include "lindelta/rt/periodic.hpp"
#include "lindelta/rt/realtime.hpp"
#include "lindelta/io/write_error.hpp"
#include "lindelta/run/cycle.hpp"
#include "lindelta/run/torque_stats.hpp"
#include "lindelta/trajectory/payload.hpp"

namespace lindelta::run {

namespace {

const char* mode_name(DriveMode m) { return m == DriveMode::Csp ? "csp" : "cst"; }

struct Loop {
  const RunOptions& opt;
  const RecordLogger* logger = nullptr;  // polled every cycle: a write error stops the motion
  CycleController& ctl;
  can::Bus& bus;
  SimRig* rig;
  double period;
  rt::PeriodicClock clock;
  rt::LatencyHistogram latency;
  std::string plant_error;

  Loop(const RunOptions& o, CycleController& c, can::Bus& b, SimRig* r, double T)
      : opt(o), ctl(c), bus(b), rig(r), period(T), clock(static_cast<std::int64_t>(T * 1e9 + 0.5)) {
    clock.start(rt::monotonic_ns() + clock.period());
  }

  const CycleState& cycle(double t) {
    const std::int64_t late = opt.pace ? clock.wait() : 0;
    const can::Nanos now = rig ? rig->hub().now() : bus.now();
    const bool stop = (opt.stop && opt.stop->load(std::memory_order_relaxed)) || (logger && logger->failed());
    // Only a moving (or enabling) run is stopped: the stop sequence's own Disable must stand.
    if (stop && (ctl.current_command() == Command::Move || ctl.current_command() == Command::Enable))
      ctl.command(Command::QuickStop);
    const CycleState& st = ctl.step(now, t, late);
    if (opt.pace) latency.add(late);
    if (rig) {
      const Status ps = rig->advance(period);
      if (ps != Status::Ok && plant_error.empty()) plant_error = fmt::format("simulated robot: {}", to_string(ps));
    }
    if (opt.on_cycle) opt.on_cycle(ctl.cycles(), t, rig);
    return st;
  }

  // Runs cycles (motion time fixed at t) until done() or `seconds` pass; true if done.
  template <typename Done>
  bool until(double seconds, double t, Done done) {
    const long n = static_cast<long>(seconds / period) + 1;
    for (long k = 0; k < n; ++k)
      if (done(cycle(t))) return true;
    return false;
  }
};

}  // namespace

RunResult run(const Setup& setup, const RunOptions& opt) {
  std::shared_ptr<const Trajectory> path = opt.path;
  if (!path) {
    const auto named = paper_trajectory(opt.trajectory);
    if (!named) throw std::invalid_argument(fmt::format("unknown trajectory '{}' (known: spiral, load-x, load-y)", opt.trajectory));
    SpiralPath p = *named;
    if (opt.duration >= 0) p.T = opt.duration;
    path = std::make_shared<const SpiralPath>(p);
  }
  Robot robot = setup.robot;
  const EffectivePayload payload = effective_payload(opt.payload, *path, robot.m_load);
  robot.m_load = payload.kg;
  for (const double v : {opt.duration, opt.dwell})
    if (!std::isfinite(v) || v > 86400) throw std::invalid_argument(fmt::format("duration or dwell {:.6g} s: must be finite and at most 86400 s", v));
  ControllerConfig cfg = setup.config;
  // A simulated machine of its own carries the payload given or named by the
  // path; the model's robot.payload is the model's belief, not the machine's.
  if (cfg.sim.machine && std::string_view(payload.source) != "robot.payload") cfg.sim.machine->m_load = payload.kg;
  if (opt.mode) cfg.mode = *opt.mode;
  const double period = 1.0 / cfg.cycle_rate;
  const double duration = opt.duration >= 0 ? opt.duration : path->duration();
  const auto say = [&](const std::string& s) {
    if (opt.info) opt.info(s);
  };

  std::filesystem::create_directories(opt.out_dir);
  RunResult res;
  RunReport& rep = res.report;
  rep.trajectory = opt.path ? std::string(path->name()) : opt.trajectory;
  rep.mode = mode_name(cfg.mode);
  rep.bus = opt.bus;
  rep.rate = cfg.cycle_rate;
  rep.payload_kg = payload.kg;
  rep.payload_source = payload.source;
  rep.record = opt.record.describe();
  say(fmt::format("payload: {} kg ({})", payload.kg, payload.source));

  // The bus: simulated drives and robot, or a SocketCAN interface.
  std::unique_ptr<SimRig> rig;
  std::unique_ptr<can::SocketCanBus> socket;
  if (opt.bus == "sim") {
    rig = std::make_unique<SimRig>(robot, cfg, opt.sim_start);
  } else {
    socket = std::make_unique<can::SocketCanBus>(opt.bus);
  }
  can::Bus& bus = rig ? rig->master_bus() : *socket;

  canopen::Master master(bus, master_config(cfg));
  const canopen::BusBudget& b = master.budget();
  rep.bus_budget = fmt::format("{} frames, {} bits nominal / {} worst per cycle = {:.1f} % / {:.1f} % of {} bit/s at {} Hz",
                               b.frames, b.bits_nominal, b.bits_worst, 100 * b.load_nominal, 100 * b.load_worst,
                               cfg.bus.bitrate, cfg.cycle_rate);
  say("bus budget: " + rep.bus_budget);
  if (!b.fits())
    throw std::runtime_error(fmt::format("bus budget exceeded: worst case {:.1f} % of the bus (> 100 %): lower the cycle rate or the PDO sizes",
                                         100 * b.load_worst));
  if (b.load_worst > 0.9) say(fmt::format("warning: worst-case bus load {:.1f} % is above 90 %", 100 * b.load_worst));

  // Set-up: may block and throw (nothing is enabled yet).
  master.configure();
  master.start();
  say(fmt::format("{} drives configured ({}), operational", master.size(), rep.mode));

  RecordLogger logger(opt.out_dir + "/run.csv", 1 << 15, opt.keep_rows, opt.record);
  if (opt.realtime) {
    const rt::RealtimeReport rr = rt::make_thread_realtime(80);
    rep.realtime = fmt::format("memory {}, {}", rr.memory_locked ? "locked" : "not locked",
                               rr.fifo ? fmt::format("SCHED_FIFO {}", rr.priority) : std::string("normal scheduling"));
    for (const auto& w : rr.warnings) say("warning: " + w);
  } else {
    rep.realtime = "not requested";
  }

  CycleController ctl(robot, cfg, master, &logger);
  Loop loop(opt, ctl, bus, rig.get(), period);
  loop.logger = &logger;
  std::unique_ptr<Motion> motion;

  const auto finish = [&](const std::string& error) {
    if (!error.empty() && res.error.empty()) res.error = error;
    logger.finish();
    if (logger.failed() && res.error.empty()) res.error = std::string("run.csv not written: ") + logger.error();
    res.rows = logger.rows();
    res.completed = res.error.empty();
    rep.completed = res.completed;
    rep.outcome = res.completed ? "completed" : res.error;
    rep.path = logger.path_stats().result();
    rep.motion = logger.motion_stats().result();
    rep.rows_written = logger.rows_written();
    rep.rows_seen = logger.rows_seen();
    if (res.completed)
      res.status = ExitStatus::Ok;
    else if (logger.failed())
      res.status = ExitStatus::WriteError;
    else if (!res.moved)
      res.status = ExitStatus::Refused;
    else if (opt.stop && opt.stop->load())
      res.status = ExitStatus::OperatorStop;
    else
      res.status = ExitStatus::FaultStop;
    CycleStats& cs = rep.cycles;
    cs.cycles = ctl.cycles();
    cs.latency_p50_us = loop.latency.quantile_ns(0.5) * 1e-3;
    cs.latency_p99_us = loop.latency.quantile_ns(0.99) * 1e-3;
    cs.latency_p999_us = loop.latency.quantile_ns(0.999) * 1e-3;
    cs.latency_max_us = loop.latency.max_ns() * 1e-3;
    cs.latency_mean_us = loop.latency.mean_ns() * 1e-3;
    cs.overruns = loop.clock.overruns();
    cs.ring_drops = logger.dropped();
    cs.torque_clamped = ctl.clamped_cycles();
    const canopen::MasterStats& ms = master.stats();
    cs.bus_tx_full = ms.tx_full;
    cs.bus_tx_errors = ms.tx_errors;
    cs.bus_rx_errors = ms.rx_errors;
    cs.bus_error_frames = ms.error_frames;
    cs.unexpected_frames = ms.unexpected;
    cs.malformed_frames = ms.malformed;
    try {
      write_report_files(rep, opt.out_dir);
    } catch (const io::WriteError& e) {  // the drives are already stopped: say so, exit 8
      if (res.completed) res.error = fmt::format("report not written: {}", e.what());
      res.completed = false;
      res.status = ExitStatus::WriteError;
      say(fmt::format("error: report not written: {}", e.what()));
    }
    const canopen::ReleaseResult rel = master.release();  // 0x1016 put back, NMT pre-operational
    for (const auto& e : rel.restore_failed) say(fmt::format("warning: leaving the bus: {}", e.what()));
    for (int node : rel.nmt_failed) say(fmt::format("warning: leaving the bus: node {}: NMT not sent", node));
    return res;
  };

  // Read where the robot is: PDO exchange with the drives still disabled.
  ctl.command(Command::Idle);
  if (!loop.until(0.5, 0.0, [](const CycleState& s) { return s.feedback; }))
    return finish("no TPDO from every drive within 0.5 s: check PDO mapping and wiring");
  loop.until(0.01, 0.0, [](const CycleState&) { return false; });  // a few fresh samples
  if (!master.healthy()) return finish(fmt::format("refusing to move: {}", master.reason()));
  for (int i = 0; i < 3; ++i) {
    const canopen::Cia402State s = master.drive(i).state();
    if (s == canopen::Cia402State::Fault || s == canopen::Cia402State::FaultReactionActive)
      return finish(fmt::format("refusing to move: drive {} (node {}) is in fault", i + 1, master.drive(i).node()));
  }
  const Vec3 d0 = ctl.measured_position();
  Data data;
  const Status fk = joint_state(robot, data, d0, Vec3::Zero());
  if (fk != Status::Ok)
    return finish(fmt::format("refusing to move: actual slider positions ({:.4f}, {:.4f}, {:.4f}) m: {}{}", d0[0], d0[1],
                              d0[2], to_string(fk), data.chain >= 0 ? fmt::format(" (chain {})", data.chain + 1) : ""));
  const Vec3 P0 = data.P;
  say(fmt::format("robot at ({:.4f}, {:.4f}, {:.4f}) m", P0.x(), P0.y(), P0.z()));

  // Check the whole commanded motion before anything moves.
  try {
    motion = std::make_unique<Motion>(plan_motion(robot, P0, path, duration, cfg.cycle_rate, cfg.limits, ctl.torque_limit()));
  } catch (const MotionError& e) {
    return finish(fmt::format("refusing to move: {}", e.what()));
  }
  say(fmt::format("motion: approach {:.3f} s, {} {:.3f} s, stop {:.3f} s", motion->approach.T, rep.trajectory,
                  motion->path_duration, motion->stop.T));
  ctl.set_motion(motion.get());
  {
    const double rows_per_s = opt.record.kind == RecordChoice::Kind::Every ? cfg.cycle_rate / opt.record.every : cfg.cycle_rate;
    const double bytes_per_s = rows_per_s * static_cast<double>(RecordLogger::typical_row_bytes());
    const double seconds = motion->t_end() + 0.1 + opt.dwell;
    say(fmt::format("record: {} (--record {}) grows about {:.0f} kB/s{}, about {:.1f} MB for this {:.1f} s motion",
                    logger.path(), opt.record.describe(), bytes_per_s / 1e3,
                    opt.record.kind == RecordChoice::Kind::Path ? " while on the path" : "", bytes_per_s * seconds / 1e6,
                    seconds));
  }

  const auto stop_drives = [&](const std::string& why) {
    ctl.command(Command::QuickStop);
    loop.until(1.0, motion->t_end(), [](const CycleState& s) { return s.all_stopped; });
    ctl.command(Command::Disable);
    loop.until(1.0, motion->t_end(), [](const CycleState& s) { return s.all_disabled; });
    return finish(why);
  };
  const auto fault_text = [&](const CycleState& s) {
    if (!loop.plant_error.empty()) return loop.plant_error;
    if (logger.failed()) return std::string("run.csv not written, motion stopped: ") + logger.error();
    if (opt.stop && opt.stop->load()) return std::string("stopped by the operator (quick stop)");
    return std::string(s.reason && *s.reason ? s.reason : "quick stop");
  };

  ctl.command(Command::Enable);
  res.moved = true;
  if (!loop.until(2.0, 0.0, [](const CycleState& s) { return s.all_enabled || s.fault; }))
    return stop_drives("drives did not reach Operation enabled within 2 s");
  if (ctl.state().fault) return stop_drives(fault_text(ctl.state()));

  // Move: hold the start 0.1 s, run the motion, hold its end for the dwell.
  ctl.command(Command::Move);
  const long hold = static_cast<long>(0.1 / period);
  const long dwell = static_cast<long>(std::max(0.0, opt.dwell) / period);
  const long n = static_cast<long>(std::ceil(motion->t_end() / period));
  for (long k = -hold; k <= n + dwell; ++k) {
    const CycleState& s = loop.cycle(static_cast<double>(k) * period);
    if (s.fault || ctl.current_command() == Command::QuickStop || !loop.plant_error.empty())
      return stop_drives(fault_text(s));
  }
  ctl.command(Command::Disable);
  if (!loop.until(1.0, motion->t_end(), [](const CycleState& s) { return s.all_disabled || s.fault; }))
    return stop_drives("drives did not disable within 1 s");
  say("motion completed; drives disabled");
  return finish("");
}

}  // namespace lindelta::run
