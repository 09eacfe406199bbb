// The CANopen master (CiA 301 + CiA 402) for lindelta's drives on one bus.
//
// Set-up (blocks, allocates, throws): configure() resets each node (NMT),
// waits for its boot-up and configures it step by step (0x1000, 0x1018, faults,
// 0x6502, 0x6076, PDOs the CiA 301 way, 0x60C2, 0x1006, heartbeats, quick stop,
// the mode with Halt clear confirmed by 0x6061); start() switches the nodes to
// operational. A failure throws BringUpError (what failed, on which node and
// object); the SDO helpers throw SdoError. Every wait can be cancelled
// (set_cancel). release() leaves the bus cleanly on every exit path.
// docs/canopen.md gives the order and what is tolerated.
//
// Per cycle (noexcept, no allocation, no lock): read(now) drains the received
// frames into the drive proxies and checks heartbeats; the caller computes its
// setpoints through drive(i); write(now) sends each drive's RPDO and then one
// SYNC, so every axis's setpoint lands in the same SYNC period. The caller
// schedules write() at fixed absolute times (no drift).
#pragma once
#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <span>
#include <vector>

#include "lindelta/can/bus.hpp"
#include "lindelta/can/error_frame.hpp"
#include "lindelta/canopen/bring_up_error.hpp"
#include "lindelta/canopen/bus_budget.hpp"
#include "lindelta/canopen/drive_proxy.hpp"
#include "lindelta/canopen/master_config.hpp"
#include "lindelta/canopen/sdo_client.hpp"
#include "lindelta/canopen/sdo_error.hpp"

namespace lindelta::canopen {

// A fault found at bring-up and reset there (MasterConfig::reset_faults).
struct ClearedFault {
  int node = 0;
  std::uint16_t error_code = 0;  // 0x603F before the reset (describe_emcy() gives its meaning)
};

// What release() could not do (it never throws for what the bus or a drive does).
struct ReleaseResult {
  std::vector<SdoError> restore_failed;  // 0x1016 entries that could not be put back
  std::vector<int> nmt_failed;           // nodes the NMT command could not be sent to
  bool ok() const noexcept { return restore_failed.empty() && nmt_failed.empty(); }
};

// One EMCY as received (the report lists them: time, node, meaning).
struct EmcyRecord {
  can::Nanos time{0};  // bus time of the read() that took it
  int node = 0;
  Emcy emcy;
  bool stops = false;  // per MasterConfig::emcy: made the drive unhealthy; else a warning
};

struct MasterStats {
  std::uint64_t cycles = 0;
  std::uint64_t frames = 0;       // received
  std::uint64_t unexpected = 0;   // a COB-ID nobody here expects
  std::uint64_t malformed = 0;    // an expected COB-ID with the wrong length / RTR
  std::uint64_t tx_full = 0;      // sends refused with a full buffer (ENOBUFS)
  std::uint64_t tx_errors = 0;
  std::uint64_t rx_errors = 0;
  std::uint64_t error_frames = 0;
  can::BusErrors bus;             // conditions seen since start (ORed)
  bool bus_off = false;           // live until an error frame reports a restart
};

class Master {
 public:
  // Validates the configuration (validate(): throws std::invalid_argument naming the field).
  Master(can::Bus& bus, MasterConfig config);
  ~Master();  // release() if nobody did
  Master(const Master&) = delete;
  Master& operator=(const Master&) = delete;

  // Throw BringUpError.
  void configure();
  void start();
  // Faults reset by configure() (reset_faults), in the order they were found.
  const std::vector<ClearedFault>& faults_cleared() const noexcept { return cleared_; }

  // From now on every blocking call except release() looks at *flag before each
  // step of its waits (at most 10 ms of bus time apart) and, once it is true,
  // abandons what it was doing and throws BringUpError(Cancelled). nullptr: never.
  void set_cancel(const std::atomic<bool>* flag) noexcept { cancel_ = flag; }

  // Leaves the bus (call it on every exit path, with the drives already at rest):
  // no more SYNC or RPDOs; NMT enter pre-operational to every drive (it keeps its
  // CiA 402 state, answers SDOs and ignores PDOs); every drive's 0x1016 entry the
  // master changed put back as it was read at bring-up, while the master's own
  // heartbeat still runs; then that heartbeat stops. Never cancelled; idempotent.
  ReleaseResult release();

  void read(can::Nanos now) noexcept;
  void write(can::Nanos now) noexcept;

  std::size_t size() const noexcept { return drives_.size(); }
  DriveProxy& drive(std::size_t i) noexcept { return drives_[i]; }
  const DriveProxy& drive(std::size_t i) const noexcept { return drives_[i]; }
  const MasterStats& stats() const noexcept { return stats_; }
  // Every EMCY since configure(), in order: the first emcy_log_capacity kept, all counted.
  static constexpr std::size_t emcy_log_capacity = 64;
  std::span<const EmcyRecord> emcy_log() const noexcept {
    return {emcy_log_.data(), std::min<std::size_t>(emcy_count_, emcy_log_capacity)};
  }
  std::uint64_t emcy_count() const noexcept { return emcy_count_; }
  const MasterConfig& config() const noexcept { return cfg_; }
  const BusBudget& budget() const noexcept { return budget_; }
  bool running() const noexcept { return running_; }
  bool all_enabled() const noexcept;
  // All drives healthy and the bus fine; reason() names the first problem.
  bool healthy() const noexcept;
  const char* reason() const noexcept;

  // Blocking SDO helpers (set-up only, never in the cycle). A failed transfer
  // throws SdoError; sdo_try_write returns the drive's abort code (0: done) instead.
  std::vector<std::uint8_t> sdo_upload(int node, std::uint16_t index, std::uint8_t sub);
  void sdo_download(int node, std::uint16_t index, std::uint8_t sub, std::span<const std::uint8_t> data);
  std::uint32_t sdo_read_u32(int node, std::uint16_t index, std::uint8_t sub);  // 1..4 bytes, zero-extended
  void sdo_write(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes);
  std::uint32_t sdo_try_write(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes);
  // Drive i's statusword and position read by SDO into its feedback (fresh stays
  // false): for a drive that sends no TPDO any more, e.g. pre-operational after
  // an NMT error, or after release(). Never cancelled. False (feedback unchanged)
  // if it does not answer.
  bool refresh_feedback(std::size_t i);

  // --- homing (CiA 402 mode 6) in the cycle: canopen/homing.hpp, docs/homing.md ---
  // noexcept, allocation-free; the SDO steps run in the cycle (SdoScript), one
  // request at a time for all drives, every sdo_gap() cycles at most.
  // Begins homing drive i (its power stage off): configures it for homing, then
  // waits for start_homing(). False if the bus is not running or it is homing.
  bool begin_homing(std::size_t i, can::Nanos now) noexcept;
  // Drive i's start: bit 4 rises in the first write() with the drive Ready and
  // in Operation enabled after a controlword with bit 4 clear.
  void start_homing(std::size_t i) noexcept;
  // Every drive still homing fails with `why` (bit 4 low at once); each goes
  // back to the run's mode once its power stage is off.
  void abort_homing(const char* why) noexcept;
  // A drive's homing is under way (neither Idle nor Done).
  bool homing_active() const noexcept;
  // Cycles between two SDO requests in the cycle: one request and its answer
  // (270 bits worst case) fit in the bus time the PDOs and SYNC leave free.
  int sdo_gap() const noexcept { return sdo_gap_; }

 private:
  struct SetupLinkImpl;  // the master's side of a drive's set-up (drive_setup.hpp)

  // How a blocking transfer ended (master_sdo.cpp); never thrown, the caller decides.
  struct Transfer {
    enum class End : std::uint8_t { Done, Failed, Rebooted, Cancelled } end = End::Done;
    SdoFailure failure = SdoFailure::AbortedByDrive;  // if Failed
    std::uint32_t abort_code = 0;
  };
  bool cancelled() const noexcept { return cancel_ && !uncancellable_ && cancel_->load(std::memory_order_relaxed); }
  [[noreturn]] void throw_cancelled(int node, std::uint16_t index = 0, std::uint8_t sub = 0) const;
  void produce_heartbeat(can::Nanos now) noexcept;
  Transfer transfer(int node, SdoDirection dir, std::uint16_t index, std::uint8_t sub,
                    std::span<const std::uint8_t> data = {});
  SdoError sdo_error(int node, SdoDirection dir, std::uint16_t index, std::uint8_t sub, const Transfer& t,
                     std::span<const std::uint8_t> data = {}) const;
  enum class Wait : std::uint8_t { Done, Timeout, BusFailed, Cancelled };
  Wait wait_until(can::Nanos deadline, bool (Master::*done)() const);
  // One frame in (or the timeout), the master's heartbeat kept up meanwhile.
  Wait receive_one(can::Nanos timeout);
  Wait send_nmt(NmtCommand c, int node);
  // Throws BringUpError for a wait that did not end Done (BusFailure / Cancelled).
  void check(Wait w, const char* what) const;
  void dispatch(const can::Frame& f, can::Nanos now) noexcept;
  DriveProxy* find(int node) noexcept;
  bool all_booted() const;
  bool all_operational() const;
  void reset_nodes();
  void configure_with_retries(DriveProxy& d);
  // master_homing.cpp
  void homing_read(can::Nanos now) noexcept;
  void homing_write(can::Nanos now) noexcept;
  void homing_step(DriveProxy& d, can::Nanos now) noexcept;
  void homing_running(DriveProxy& d, can::Nanos now) noexcept;
  void homing_fail(DriveProxy& d, can::Nanos now, const char* why) noexcept;
  void homing_restore(DriveProxy& d, can::Nanos now) noexcept;
  void sdo_in_cycle_read(can::Nanos now) noexcept;
  void sdo_in_cycle_write(can::Nanos now) noexcept;

  can::Bus& bus_;
  MasterConfig cfg_;
  std::vector<DriveProxy> drives_;
  std::array<std::int8_t, 128> by_node_{};
  BusBudget budget_{};
  MasterStats stats_{};
  SdoClient sdo_;
  bool running_ = false;      // SYNC and RPDOs from write()
  bool heartbeat_on_ = false; // the master's heartbeat, from write() and every blocking wait
  bool uncancellable_ = false;
  bool needs_release_ = false;
  const std::atomic<bool>* cancel_ = nullptr;
  // Per drive: the 0x1016 entry the master changed, as it was before.
  struct ConsumerEntry {
    std::uint8_t sub = 0;
    std::uint32_t before = 0;
    bool changed = false;
  };
  std::vector<ConsumerEntry> consumer_;
  std::vector<ClearedFault> cleared_;
  std::array<EmcyRecord, emcy_log_capacity> emcy_log_{};
  std::uint64_t emcy_count_ = 0;
  can::Nanos next_hb_{0};
  int guard_node_ = 0;             // the node being configured ...
  std::uint32_t guard_boots_ = 0;  // ... and its boot-up count when that started
  double period_ = 1e-3;
  bool configuring_ = false;  // our own NMT reset's boot-ups are expected: no reference lost by them
  // SDO in the cycle (homing): its own client, one transfer at a time.
  SdoClient cyc_sdo_;
  int cyc_drive_ = -1;  // whose transfer is in flight
  std::size_t cyc_next_ = 0;
  std::uint64_t cyc_last_ = 0;
  int sdo_gap_ = 2;
};

}  // namespace lindelta::canopen
