// The cell's control cycle, on its own (real-time) thread: it owns the
// Controller and, with --bus sim, the simulated drives and robot. Before each
// cycle it drains the command ring; after it, it publishes a Snapshot and its
// events, and pushes the record row, each through a lock-free ring. Nothing
// else reaches it: in the loop it allocates, locks and throws nothing (the
// cell's tests count its allocations while clients flood the server).
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>

#include "lindelta/cell/cell_target.hpp"
#include "lindelta/cell/messages.hpp"
#include "lindelta/controller/controller.hpp"
#include "lindelta/model/data.hpp"
#include "lindelta/rt/latency_histogram.hpp"
#include "lindelta/rt/spsc_ring.hpp"
#include "lindelta/sim/rig.hpp"

namespace lindelta::cell {

struct CycleOptions {
  bool pace = true;        // wait for each period (else back to back: sim only)
  bool realtime = true;    // mlockall + SCHED_FIFO when permitted
  double base_payload = 0; // [kg] robot.payload: the model's payload while no job runs
  // Called on the cycle thread after every cycle (tests: the thread's allocation count).
  std::size_t (*probe)() noexcept = nullptr;
  // Tests: run on the cycle thread after every cycle with the simulated rig (fault injection).
  void (*sim_hook)(sim::Rig&) noexcept = nullptr;
};

class Cycle {
 public:
  // `rig` is null on a real bus. The controller is configured and the target
  // built by the caller; the cycle follows the target from its first enable.
  Cycle(controller::Controller& ctl, can::Bus& bus, sim::Rig* rig, CellTarget& target, const CycleOptions& options);
  ~Cycle();  // stop()
  void start();
  void stop();  // ends the loop and joins

  // --- the cell thread's side (single producer / consumer each) ---
  bool command(const Command& c) noexcept { return commands_.try_push(c); }
  bool next_event(CellEvent& e) noexcept { return events_.try_pop(e); }
  bool next_snapshot(Snapshot& s) noexcept { return snapshots_.try_pop(s); }
  bool next_row(controller::CycleRecord& r) noexcept {
    if (!rows_.try_pop(r)) return false;
    rows_taken_.fetch_add(1, std::memory_order_release);
    return true;
  }
  void logger_failed() noexcept { logger_failed_.store(true, std::memory_order_release); }

  // Readable from any thread.
  std::uint64_t cycles() const noexcept { return cycles_.load(std::memory_order_relaxed); }
  std::size_t probed() const noexcept { return probed_.load(std::memory_order_relaxed); }
  std::uint64_t rows_dropped() const noexcept { return rows_.dropped(); }
  std::uint64_t events_dropped() const noexcept { return events_.dropped(); }
  std::uint64_t overruns() const noexcept { return overruns_.load(std::memory_order_relaxed); }
  bool running() const noexcept { return running_.load(std::memory_order_acquire); }
  // The wake-up latencies of the paced loop (read after stop()).
  const rt::LatencyHistogram& latency() const noexcept { return latency_; }

 private:
  void loop() noexcept;
  void one(std::int64_t latency_ns) noexcept;
  void apply(const Command& c) noexcept;
  void requests() noexcept;
  void after_update() noexcept;
  void publish(std::int64_t latency_ns) noexcept;
  GroupState derive() const noexcept;
  void change_state(GroupState next) noexcept;
  void push_event(CellEvent& e) noexcept;
  void fault_event() noexcept;
  Vec3 measured_pose(bool& ok) noexcept;

  controller::Controller& ctl_;
  can::Bus& bus_;
  sim::Rig* rig_;
  CellTarget& target_;
  CycleOptions opt_;
  rt::SpscRing<Command> commands_;
  rt::SpscRing<CellEvent> events_;
  rt::SpscRing<Snapshot> snapshots_;
  rt::SpscRing<controller::CycleRecord> rows_;
  rt::LatencyHistogram latency_;
  Data fk_;
  GroupState state_ = GroupState::Disabled;
  const char* cause_ = "start";
  bool enable_req_ = false, disable_req_ = false, reset_req_ = false, home_req_ = false, following_ = false;
  bool faulted_ = false, plant_failed_ = false, logger_seen_ = false;
  std::uint64_t epoch_ = 0;
  double payload_ = -1;
  double now_s_ = 0;
  std::int64_t enable_deadline_ns_ = 0;
  std::atomic<bool> quit_{false}, running_{false}, logger_failed_{false};
  std::atomic<std::uint64_t> cycles_{0}, overruns_{0}, rows_taken_{0};
  std::uint64_t rows_pushed_ = 0;
  std::atomic<std::size_t> probed_{0};
  std::thread thread_;
};

}  // namespace lindelta::cell
