// The load-test record: one row per control cycle, pushed by the cycle into a
// lock-free ring and handled by a logger thread, which feeds the report's
// statistics (every row) and writes the chosen rows to DIR/run.csv. The
// cycle never blocks on the logger: a full ring drops the row and counts it.
// Nothing is kept in memory per row (unless a test asks), so memory does not
// grow with the run.
//
// A write error (disk full, I/O error) never escapes the logger thread: the
// file is cut back to its last whole row, writing stops, and failed() turns
// true — a lock-free flag the loop polls every cycle to stop the motion —
// with error() naming the file and the errno text.
#pragma once
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "lindelta/controller/cycle_record.hpp"
#include "lindelta/model/types.hpp"
#include "lindelta/rt/spsc_ring.hpp"

namespace lindelta::run {

using controller::CycleRecord;
using controller::Segment;

extern const char* const run_csv_header;
// One run.csv row, '\n' ended, appended to `out`; a value the cycle did not
// have (nothing commanded, no reference) is an empty field.
void append_csv_row(std::string& out, const CycleRecord& r);

// Which rows go to run.csv (`--record`): all, the path's only (segment "path"),
// or every N-th cycle. The report's statistics always see every row.
struct RecordChoice {
  enum class Kind : std::uint8_t { All, Path, Every };
  Kind kind = Kind::All;
  std::uint32_t every = 1;
  bool wants(const CycleRecord& r) const noexcept;
  std::string describe() const;  // "all", "path", "every=10"
};
// "all", "path" or "every=N" (1 ≤ N ≤ 10⁶); nullopt with `why` otherwise.
std::optional<RecordChoice> parse_record_choice(std::string_view text, std::string& why);

class TorqueStats;

class RecordLogger {
 public:
  // Creates the file and writes its header (throws io::WriteError naming it).
  // keep_rows: also keep every row in memory (tests only: memory grows).
  RecordLogger(const std::string& csv_path, std::size_t ring_capacity, bool keep_rows = false,
               RecordChoice choice = {});
  ~RecordLogger();  // finish()
  RecordLogger(const RecordLogger&) = delete;
  RecordLogger& operator=(const RecordLogger&) = delete;

  bool push(const CycleRecord& r) noexcept { return ring_.try_push(r); }  // the cycle's side
  // Handles every row pushed so far, closes the file, stops the thread; idempotent.
  void finish() noexcept;

  // The cycle's side, lock-free: a write failed; error() is then set for good.
  bool failed() const noexcept { return failed_.load(std::memory_order_acquire); }
  const char* error() const noexcept { return failed() ? error_.data() : ""; }  // "out/run.csv: No space left on device"

  // After finish():
  std::uint64_t dropped() const noexcept { return ring_.dropped(); }
  std::uint64_t rows_seen() const noexcept { return seen_; }        // rows that reached the logger
  std::uint64_t rows_written() const noexcept { return written_; }  // whole rows in run.csv
  const TorqueStats& path_stats() const noexcept { return *path_; }
  const TorqueStats& motion_stats() const noexcept { return *motion_; }
  // Statistics per move of the job (rows with 0 <= move < n); call
  // track_moves(n) before the first push.
  void track_moves(std::size_t n);
  const std::vector<TorqueStats>& move_stats() const noexcept { return moves_; }
  const std::vector<CycleRecord>& rows() const noexcept { return rows_; }  // keep_rows only
  const std::string& path() const noexcept { return path_name_; }
  const RecordChoice& choice() const noexcept { return choice_; }

  // Bytes of a typical row, for the log's growth rate printed at start.
  static std::size_t typical_row_bytes();

 private:
  struct Writer;
  void loop();
  void drain();
  void fail(const std::string& text) noexcept;
  std::uint64_t rows_on_disk() const noexcept;

  rt::SpscRing<CycleRecord> ring_;
  std::string path_name_;
  RecordChoice choice_;
  bool keep_rows_;
  std::vector<CycleRecord> rows_;
  std::unique_ptr<Writer> writer_;
  std::unique_ptr<TorqueStats> path_, motion_;
  std::vector<TorqueStats> moves_;
  std::uint64_t seen_ = 0, written_ = 0;
  std::array<char, 256> error_{};
  std::atomic<bool> failed_{false};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace lindelta::run
