#include "lindelta/cell/cell.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "cell_impl.hpp"
#include "lindelta/control/motion_check.hpp"
#include "lindelta/rt/periodic.hpp"

namespace lindelta::cell {

double monotonic_s() { return static_cast<double>(rt::monotonic_ns()) * 1e-9; }

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : std::string("null"); }

std::string vec_json(const Vec3& v) {
  if (!v.allFinite()) return "null";
  return fmt::format("[{},{},{}]", num(v.x()), num(v.y()), num(v.z()));
}

// --- Worker ---

Worker::Worker(std::function<void()> idle, std::chrono::microseconds tick)
    : idle_(std::move(idle)), tick_(tick), thread_([this] { loop(); }) {}

Worker::~Worker() { stop(); }

void Worker::post(std::function<void()> fn) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    tasks_.push_back(std::move(fn));
  }
  cv_.notify_one();
}

void Worker::stop() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    quit_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void Worker::loop() {
  std::deque<std::function<void()>> now;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait_for(lock, tick_, [this] { return quit_ || !tasks_.empty(); });
      if (quit_ && tasks_.empty()) return;
      now.swap(tasks_);
    }
    for (auto& fn : now) fn();
    now.clear();
    if (idle_) idle_();
  }
}

// --- set-up ---

Cell::Impl::Impl(const Setup& s, const CellOptions& o) : setup(s), opt(o), robot(s.robot) {
  const ControllerConfig& cfg = setup.config;
  if (!opt.log) opt.log = [](std::string_view line) { std::fprintf(stderr, "%.*s\n", static_cast<int>(line.size()), line.data()); };
  robot.m_load = setup.robot.m_load;
  open_bus();
  ctl = std::make_unique<controller::Controller>(robot, *bus, master_config(cfg), cycle_config(cfg),
                                                 controller::make_law(cfg.mode, cfg.gains));
  plan_options.limits = motion_limits(cfg);
  plan_options.check_rate = cfg.cycle_rate;
  plan_options.margin = std::max(plan_options.margin, ctl->law().torque_headroom());
  TargetConfig tc;
  tc.period = 1.0 / cfg.cycle_rate;
  tc.override_ramp = cfg.serve.override_ramp;
  tc.stop_ramp = cfg.serve.stop_ramp;
  tc.jog_acceleration = cfg.manual.acceleration;
  tc.jog_jerk = cfg.manual.jerk;
  tc.slider_velocity = cfg.limits.max_velocity;
  tc.capacity = static_cast<std::size_t>(2 * cfg.serve.queue + 4);
  target = std::make_unique<CellTarget>(robot, tc, opt.sim_start);
  CycleOptions co;
  co.pace = opt.pace;
  co.realtime = opt.realtime;
  co.base_payload = setup.robot.m_load;
  co.probe = opt.probe;
  co.sim_hook = opt.sim_hook;
  cycle = std::make_unique<Cycle>(*ctl, *bus, rig.get(), *target, co);
  RecordLimits rl;
  rl.file_bytes = static_cast<std::uint64_t>(cfg.serve.record_file_mb * 1048576.0);
  rl.files = cfg.serve.record_files;
  record = std::make_unique<RecordFiles>(opt.out_dir, rl, [this](controller::CycleRecord& r) { return cycle->next_row(r); });
  serve::Options so = opt.server;
  so.max_connections = static_cast<std::size_t>(cfg.serve.max_connections);
  so.read_only_without_token = so.read_only_without_token || cfg.serve.read_only_without_token;
  so.log = [this](std::string_view line) { opt.log(line); };
  server = std::make_unique<serve::Server>(so);
  add_methods();
}

Cell::Impl::~Impl() {
  // The planner before the cell thread: a plan it finishes posts its parts to the cell thread.
  if (server) server->stop();
  if (planner) planner->stop();
  if (cell_thread) cell_thread->stop();
  if (cycle) cycle->stop();
  if (record) record->stop();
}

void Cell::Impl::open_bus() {
  const ControllerConfig& cfg = setup.config;
  if (opt.bus == "sim") {
    rig = std::make_unique<sim::Rig>(robot, cfg.sim, cfg.axis, opt.sim_start);
    bus = &rig->master_bus();
  } else {
    if (!opt.pace) throw std::invalid_argument("unpaced cycles are only for the simulated bus");
    socket = std::make_unique<can::SocketCanBus>(opt.bus);
    bus = socket.get();
  }
}

Cell::Cell(const Setup& setup, const CellOptions& options) : impl_(std::make_unique<Impl>(setup, options)) {}
Cell::~Cell() = default;

void Cell::start() {
  Impl& m = *impl_;
  m.ctl->configure();
  m.planner = std::make_unique<Worker>();
  m.cell_thread = std::make_unique<Worker>([&m] { m.tick(); });
  m.server->start();  // binds: an address in use fails here, before any file is written
  m.record->start();
  m.cycle->start();
  m.log_event(fmt::format(R"({{"t":{},"event":"start","bus":"{}","listen":"{}","port":{}}})", num(monotonic_s()),
                          m.opt.bus, m.opt.server.listen, m.server->port()));
}

std::uint16_t Cell::port() const { return impl_->server->port(); }
std::size_t Cell::probed() const noexcept { return impl_->cycle->probed(); }
std::uint64_t Cell::cycles() const noexcept { return impl_->cycle->cycles(); }

int Cell::run(const std::atomic<int>* signal, const std::atomic<int>* signals) {
  Impl& m = *impl_;
  int seen = 0;
  while (!m.finished.load(std::memory_order_acquire)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const int n = signals ? signals->load() : (signal && signal->load() ? 1 : 0);
    if (n > seen) {
      if (seen == 0) m.cell_thread->post([&m] { m.begin_shutdown(std::nullopt); });
      else m.cell_thread->post([&m, s = signal->load()] { m.send(Command{CommandKind::QuickStop, 0, Vec3::Zero(), 0, static_cast<std::uint64_t>(s)}); });
      seen = n;
    }
  }
  m.server->stop();  // the shutdown reply is flushed, every client closed (1001)
  m.planner->stop();  // before the cell thread, which takes what it planned (and frees it if not queued)
  m.cell_thread->stop();
  m.cycle->stop();
  const canopen::ReleaseResult rr = m.ctl->release();
  static_cast<void>(rr);
  m.record->stop();
  m.log_event(fmt::format(R"({{"t":{},"event":"exit","cycles":{},"rows":{},"rotations":{},"rows_dropped":{}}})",
                          num(monotonic_s()), m.cycle->cycles(), m.record->rows(), m.record->rotations(),
                          m.cycle->rows_dropped()));
  return m.record->failed() ? 8 : 0;  // run::ExitStatus::WriteError
}

// --- the cell thread ---

// Events and snapshots in the order of their cycles: a cycle pushes its
// events before its snapshot, so after the snapshots are taken every event up
// to the last of them is there too. An event is handled just before the
// snapshot of its cycle (a `done` never meets the rest pose of the cycle
// before: the next job is planned from where this one ended), and a waiter
// judges a snapshot only after that cycle's `state` went out (a reply never
// overtakes its notification). Events of a later cycle wait for its snapshot.
void Cell::Impl::tick() {
  Snapshot s;
  while (cycle->next_snapshot(s)) snapshots.push_back(s);
  CellEvent e;
  while (cycle->next_event(e)) events.push_back(e);
  std::size_t k = 0;
  for (const Snapshot& t : snapshots) {
    for (; k < events.size() && events[k].cycle <= t.cycle; ++k) on_event(events[k]);
    on_snapshot(t);
  }
  if (!cycle->running())  // the cycle has ended: nothing more will come
    for (; k < events.size(); ++k) on_event(events[k]);
  events.erase(events.begin(), events.begin() + static_cast<std::ptrdiff_t>(k));
  snapshots.clear();
  target->collect();
  if (record->failed()) cycle->logger_failed();
  judge_waiters();
}

bool Cell::Impl::send(const Command& c) {
  if (cycle->command(c)) return true;
  opt.log("cell: the command ring is full (the cycle is not running?)");
  return false;
}

GroupState Cell::Impl::state() const {
  const GroupState s = have_snap ? snap.state : GroupState::Disabled;
  if (s == GroupState::ErrorStop) return s;
  return stopping && s != GroupState::Disabled ? GroupState::Stopping : s;
}

void Cell::Impl::wait_for(std::function<bool(GroupState)> done, double timeout, std::function<void()> on_timeout) {
  waiters.push_back(Waiter{std::move(done), snap.cycle + 3, monotonic_s() + timeout, std::move(on_timeout)});
}

void Cell::Impl::judge_waiters() {
  const double now = monotonic_s();
  for (std::size_t k = 0; k < waiters.size();) {
    Waiter& w = waiters[k];
    bool over = false;
    if (have_snap && snap.cycle >= w.after_cycle) over = w.done(snap.state);
    if (!over && now > w.deadline) {
      if (w.on_timeout) w.on_timeout();
      over = true;
    }
    if (over) waiters.erase(waiters.begin() + static_cast<std::ptrdiff_t>(k));
    else ++k;
  }
}

}  // namespace lindelta::cell
