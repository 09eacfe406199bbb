#include "lindelta/run/record.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

namespace lindelta::run {

const char* to_string(Phase p) noexcept {
  switch (p) {
    case Phase::Hold: return "hold";
    case Phase::Approach: return "approach";
    case Phase::Path: return "path";
    case Phase::Stop: return "stop";
    case Phase::Halt: return "halt";
    case Phase::Fault: return "fault";
  }
  return "?";
}

const char* const run_csv_header =
    "cycle,t,phase,x_ref,y_ref,z_ref,d_ref1,d_ref2,d_ref3,d1,d2,d3,tau_cmd1,tau_cmd2,tau_cmd3,"
    "tau_model1,tau_model2,tau_model3,tau_meas1,tau_meas2,tau_meas3,status1,status2,status3,latency_us";

RecordLogger::RecordLogger(const std::string& csv_path, std::size_t ring_capacity, bool keep_rows)
    : ring_(ring_capacity), path_(csv_path), keep_rows_(keep_rows) {
  file_ = std::fopen(csv_path.c_str(), "w");
  if (!file_) throw std::runtime_error(fmt::format("{}: cannot write: {}", csv_path, std::strerror(errno)));
  fmt::print(file_, "{}\n", run_csv_header);
  if (keep_rows_) rows_.reserve(1 << 16);
  thread_ = std::thread([this] { loop(); });
}

RecordLogger::~RecordLogger() {
  try {
    finish();
  } catch (...) {
  }
}

void RecordLogger::drain() {
  CycleRecord r;
  while (ring_.try_pop(r)) {
    const auto v = [](const Vec3& x) { return fmt::format("{:.9g},{:.9g},{:.9g}", x[0], x[1], x[2]); };
    fmt::print(file_, "{},{:.6f},{},{},{},{},{},{},{},{},{},{},{:.3f}\n", r.cycle, r.t, to_string(r.phase),
               v(r.ref), v(r.d_ref), v(r.d), v(r.tau_cmd), v(r.tau_model), v(r.tau_meas), r.statusword[0],
               r.statusword[1], r.statusword[2], r.latency_ns * 1e-3);
    if (keep_rows_) rows_.push_back(r);
    written_.fetch_add(1, std::memory_order_relaxed);
  }
}

void RecordLogger::loop() {
  while (!stop_.load(std::memory_order_acquire)) {
    drain();
    std::fflush(file_);  // rows reach the disk while the robot runs, not only at the end
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  drain();
}

void RecordLogger::finish() {
  if (thread_.joinable()) {
    stop_.store(true, std::memory_order_release);
    thread_.join();
  }
  if (file_) {
    const bool bad = std::fflush(file_) != 0 || std::ferror(file_);
    std::fclose(file_);
    file_ = nullptr;
    if (bad) throw std::runtime_error(fmt::format("{}: write failed", path_));
  }
}

}  // namespace lindelta::run
