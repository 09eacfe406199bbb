// The load-test record: one row per control cycle, pushed by the cycle into a
// lock-free ring and written to DIR/run.csv by a logger thread. The cycle
// never blocks on the logger: a full ring drops the row and counts it.
#pragma once
#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "lindelta/rt/spsc_ring.hpp"
#include "lindelta/model/types.hpp"

namespace lindelta::run {

enum class Phase : std::uint8_t { Hold, Approach, Path, Stop, Halt, Fault };
const char* to_string(Phase p) noexcept;

struct CycleRecord {
  std::uint64_t cycle = 0;
  double t = 0;                    // motion time [s] of this cycle's command (0 = start of the approach)
  Phase phase = Phase::Hold;
  Vec3 ref = Vec3::Zero();         // reference platform position
  Vec3 d_ref = Vec3::Zero();       // commanded slider positions
  Vec3 d = Vec3::Zero();           // measured slider positions (TPDO, sampled at t − period)
  Vec3 tau_cmd = Vec3::Zero();     // commanded torque (CST target, CSP offset)
  Vec3 tau_model = Vec3::Zero();   // model torque of the commanded motion over the measured interval
  Vec3 tau_meas = Vec3::Zero();    // measured torque (TPDO 0x6077)
  std::array<std::uint16_t, 3> statusword{};
  std::int64_t latency_ns = 0;     // wake-up latency of this cycle
};

extern const char* const run_csv_header;

// Owns the ring and the logger thread; rows also stay in memory for the report.
class RecordLogger {
 public:
  // Opens the file (throws). keep_rows = false: write only, keep nothing in memory.
  RecordLogger(const std::string& csv_path, std::size_t ring_capacity, bool keep_rows = true);
  ~RecordLogger();  // stops and flushes
  RecordLogger(const RecordLogger&) = delete;
  RecordLogger& operator=(const RecordLogger&) = delete;

  bool push(const CycleRecord& r) noexcept { return ring_.try_push(r); }  // the cycle's side
  // Stops the thread after writing every row pushed so far; idempotent.
  void finish();
  std::uint64_t dropped() const noexcept { return ring_.dropped(); }
  const std::vector<CycleRecord>& rows() const noexcept { return rows_; }  // valid after finish()
  std::uint64_t written() const noexcept { return written_.load(); }

 private:
  void loop();
  void drain();
  rt::SpscRing<CycleRecord> ring_;
  std::FILE* file_ = nullptr;
  std::string path_;
  std::vector<CycleRecord> rows_;
  bool keep_rows_ = true;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> written_{0};
  std::thread thread_;
};

}  // namespace lindelta::run
