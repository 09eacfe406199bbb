// Cell's insides, shared by its source files: what the cell thread owns and
// the helpers of its methods. Everything here except the queues' mutexes is
// touched by the cell thread only (server handlers post to it).
#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "lindelta/can/socketcan_bus.hpp"
#include "lindelta/cell/cell.hpp"
#include "lindelta/cell/cell_target.hpp"
#include "lindelta/cell/cycle.hpp"
#include "lindelta/cell/record_files.hpp"
#include "lindelta/controller/controller.hpp"
#include "lindelta/rt/latency_histogram.hpp"
#include "lindelta/sim/rig.hpp"
#include "lindelta/trajectory/moves.hpp"

namespace lindelta::cell {

// A thread that runs posted closures in order.
class Worker {
 public:
  explicit Worker(std::function<void()> idle = {}, std::chrono::microseconds tick = std::chrono::microseconds(1000));
  ~Worker();
  void post(std::function<void()> fn);
  void stop();  // runs what was posted, then joins

 private:
  void loop();
  std::function<void()> idle_;
  std::chrono::microseconds tick_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> tasks_;
  bool quit_ = false;
  std::thread thread_;
};

// A job as the planner gets it.
struct JobRequest {
  std::uint64_t id = 0, epoch = 0;
  JobKind kind = JobKind::Move;
  Vec3 to = Vec3::Zero(), pick = Vec3::Zero();
  double lift = 0.025, payload = 0;
  Profile profile = Profile::TimeOptimal;
  std::optional<Vec3> from;  // set: plan from here (nothing outstanding), else from the last planned end
};

// A reply that waits for a group state.
struct Waiter {
  std::function<bool(GroupState)> done;  // true: answered (or failed) for this state
  std::uint64_t after_cycle = 0;         // judge only snapshots from this cycle on
  double deadline = 0;                   // CLOCK_MONOTONIC [s]
  std::function<void()> on_timeout;
};

std::string num(double v);  // JSON number, 9 significant digits; null if not finite
std::string vec_json(const Vec3& v);

struct Cell::Impl {
  Impl(const Setup& setup, const CellOptions& options);
  ~Impl();
  void open_bus();
  void add_methods();
  void add_job_methods();
  void add_motion_methods();
  void add_power_methods();
  // --- the cell thread ---
  void tick();
  void on_event(const CellEvent& e);
  void on_snapshot(const Snapshot& s);
  void judge_waiters();
  void wait_for(std::function<bool(GroupState)> done, double timeout, std::function<void()> on_timeout);
  GroupState state() const;
  serve::AppError refused(const char* method, int code, const std::string& why) const;
  void check_motion_allowed(const char* method) const;
  const DriveSnapshot* unhomed() const;  // the first incremental axis not referenced (last snapshot), or none
  void accept_job(JobRequest job, serve::Responder r);
  void planned(const JobRequest& job, std::vector<Part> parts, double duration, serve::Responder r);
  void begin_shutdown(std::optional<serve::Responder> r);
  bool send(const Command& c);
  std::string status_json() const;
  std::string latency_hist_json() const;
  std::string robot_json();  // the `robot` method's result, computed at the first call
  std::string robot_cache;
  std::string motion_json(const Snapshot& s) const;
  void log_event(const std::string& json);
  // --- the planner thread ---
  void plan(JobRequest job, serve::Responder r);
  void refuse_plan(const JobRequest& job, const std::string& why, const Vec3& point, int move, serve::Responder r);
  std::vector<Part> plan_parts(const JobRequest& job, const Vec3& from, double& duration) const;

  Setup setup;
  CellOptions opt;
  Robot robot;
  MovePlanOptions plan_options;
  std::unique_ptr<sim::Rig> rig;
  std::unique_ptr<can::SocketCanBus> socket;
  can::Bus* bus = nullptr;
  std::unique_ptr<controller::Controller> ctl;
  std::unique_ptr<CellTarget> target;
  std::unique_ptr<Cycle> cycle;
  std::unique_ptr<RecordFiles> record;
  std::unique_ptr<serve::Server> server;
  std::unique_ptr<Worker> cell_thread, planner;

  // The cell thread's view.
  Snapshot snap;
  bool have_snap = false;
  std::vector<Snapshot> snapshots;  // taken in this tick
  std::vector<CellEvent> events;    // taken, waiting for the snapshot of their cycle
  std::uint64_t next_job = 1, epoch = 0;
  int outstanding = 0;           // jobs accepted and not done (planning, queued, running)
  bool stopping = false;         // a stop or disable sent, not yet seen through
  bool shutting_down = false;
  std::atomic<bool> finished{false};
  double override_factor = 1;
  double last_jog = -1;          // CLOCK_MONOTONIC [s] of the last jog accepted
  std::string last_fault = "null";
  std::vector<Waiter> waiters;
  rt::LatencyHistogram latency;
  std::uint64_t motion_published = 0;
  double last_motion_t = 0;
  // The planner thread's: where the last planned job ends.
  Vec3 planned_end = Vec3::Zero();
  // The server threads' (handlers run one at a time): sessions with a jog dead-man hook.
  std::set<serve::SessionId> jog_hooked;
};

double monotonic_s();

// Runs `fn(responder)` on the cell thread; an AppError it throws is the reply.
template <typename Fn>
void on_cell(Cell::Impl& m, serve::Call& c, Fn fn) {
  m.cell_thread->post([r = c.later(), fn = std::move(fn)]() mutable {
    try {
      fn(r);
    } catch (const serve::AppError& e) {
      r.fail(e.code(), e.what(), e.data());
    }
  });
}

}  // namespace lindelta::cell
