// The cell's record on disk (--out DIR): run.csv rows (lindelta_ctrl run's
// columns) of every cycle in which something moved, written by a logger
// thread from the cycle's lock-free ring and rotated — run.csv becomes
// run.1.csv, run.1.csv run.2.csv, ... — once it holds `file_bytes`, keeping
// `files` of them, so a day's run keeps bounded disk; and events.log, one
// line per event (state changes, jobs, faults, calls refused), JSON lines.
#pragma once
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>

#include "lindelta/controller/cycle_record.hpp"

namespace lindelta::cell {

struct RecordLimits {
  std::uint64_t file_bytes = 64ull << 20;  // rotate run.csv past this
  int files = 16;                          // run.csv and run.1 .. run.(files−1).csv
};

class RecordFiles {
 public:
  // `next_row` is the cycle's ring. Touches no file before start().
  RecordFiles(const std::string& dir, const RecordLimits& limits,
              std::function<bool(controller::CycleRecord&)> next_row);
  ~RecordFiles();  // stop()
  // Creates DIR, moves an earlier run.csv to run.1.csv, opens run.csv and
  // events.log (appending), starts the writer; throws io::WriteError naming the file.
  void start();
  void stop();     // writes what is left, closes
  // Any non-RT thread: one line to events.log (JSON text without the newline).
  void event(std::string_view json_line);
  bool failed() const noexcept { return failed_.load(std::memory_order_acquire); }
  std::string error() const;
  std::uint64_t rows() const noexcept { return rows_.load(std::memory_order_relaxed); }
  std::uint64_t rotations() const noexcept { return rotations_.load(std::memory_order_relaxed); }
  const std::string& dir() const noexcept { return dir_; }

 private:
  void open();
  void loop();
  bool write_rows();
  void rotate();
  void fail(const std::string& what);
  std::string csv(int k) const;

  std::string dir_;
  RecordLimits limits_;
  std::function<bool(controller::CycleRecord&)> next_row_;
  std::FILE* csv_ = nullptr;
  std::FILE* events_ = nullptr;
  std::uint64_t bytes_ = 0;
  std::string line_;
  mutable std::mutex events_mutex_, error_mutex_;
  std::string error_;
  std::atomic<bool> failed_{false}, quit_{false};
  std::atomic<std::uint64_t> rows_{0}, rotations_{0};
  std::thread thread_;
};

}  // namespace lindelta::cell
