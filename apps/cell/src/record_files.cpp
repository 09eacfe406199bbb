#include "lindelta/cell/record_files.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>

#include "lindelta/io/write_error.hpp"
#include "lindelta/run/record.hpp"

namespace lindelta::cell {

namespace fs = std::filesystem;

namespace {
std::FILE* open_or_throw(const std::string& path, const char* mode) {
  std::FILE* f = std::fopen(path.c_str(), mode);
  if (!f) throw io::WriteError(path, errno);
  return f;
}
}  // namespace

RecordFiles::RecordFiles(const std::string& dir, const RecordLimits& limits,
                         std::function<bool(controller::CycleRecord&)> next_row)
    : dir_(dir), limits_(limits), next_row_(std::move(next_row)) {}

// In start(), not before: a program that fails to start (an address in use)
// leaves no record behind, and an earlier run's stays where it was.
void RecordFiles::open() {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw io::WriteError(dir_, ec.value());
  if (fs::exists(csv(0))) rotate();  // an earlier run's record is kept as run.1.csv
  if (!csv_) csv_ = open_or_throw(csv(0), "w");
  events_ = open_or_throw(dir_ + "/events.log", "a");
  std::fputs(run::run_csv_header, csv_);
  std::fputc('\n', csv_);
  bytes_ = std::strlen(run::run_csv_header) + 1;
  line_.reserve(1024);
}

RecordFiles::~RecordFiles() {
  stop();
  if (csv_) std::fclose(csv_);
  if (events_) std::fclose(events_);
}

std::string RecordFiles::csv(int k) const { return k == 0 ? dir_ + "/run.csv" : fmt::format("{}/run.{}.csv", dir_, k); }

void RecordFiles::start() {
  open();
  thread_ = std::thread([this] { loop(); });
}

void RecordFiles::stop() {
  quit_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

void RecordFiles::fail(const std::string& what) {
  {
    std::lock_guard<std::mutex> lock(error_mutex_);
    if (error_.empty()) error_ = what;
  }
  failed_.store(true, std::memory_order_release);
}

std::string RecordFiles::error() const {
  std::lock_guard<std::mutex> lock(error_mutex_);
  return error_;
}

// run.csv → run.1.csv → ... → run.(files−1).csv; the oldest is removed.
void RecordFiles::rotate() {
  if (csv_) {
    std::fclose(csv_);
    csv_ = nullptr;
  }
  std::error_code ec;
  fs::remove(csv(limits_.files - 1), ec);
  for (int k = limits_.files - 2; k >= 0; --k)
    if (fs::exists(csv(k), ec)) fs::rename(csv(k), csv(k + 1), ec);
  rotations_.fetch_add(1, std::memory_order_relaxed);
}

bool RecordFiles::write_rows() {
  controller::CycleRecord r;
  bool any = false;
  while (!failed() && next_row_(r)) {
    any = true;
    line_.clear();
    run::append_csv_row(line_, r);
    if (std::fwrite(line_.data(), 1, line_.size(), csv_) != line_.size()) {
      fail(fmt::format("{}: {}", csv(0), std::strerror(errno)));
      break;
    }
    bytes_ += line_.size();
    rows_.fetch_add(1, std::memory_order_relaxed);
    if (bytes_ >= limits_.file_bytes) {
      rotate();
      csv_ = std::fopen(csv(0).c_str(), "w");
      if (!csv_ || std::fputs(run::run_csv_header, csv_) < 0 || std::fputc('\n', csv_) < 0) {
        fail(fmt::format("{}: {}", csv(0), std::strerror(errno)));
        break;
      }
      bytes_ = std::strlen(run::run_csv_header) + 1;
    }
  }
  return any;
}

void RecordFiles::loop() {
  while (!quit_.load(std::memory_order_acquire)) {
    if (!write_rows()) {
      if (csv_ && std::fflush(csv_) != 0) fail(fmt::format("{}: {}", csv(0), std::strerror(errno)));
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  write_rows();
  if (csv_ && std::fflush(csv_) != 0) fail(fmt::format("{}: {}", csv(0), std::strerror(errno)));
}

void RecordFiles::event(std::string_view json_line) {
  std::lock_guard<std::mutex> lock(events_mutex_);
  if (!events_) return;
  std::fwrite(json_line.data(), 1, json_line.size(), events_);
  std::fputc('\n', events_);
  std::fflush(events_);
}

}  // namespace lindelta::cell
