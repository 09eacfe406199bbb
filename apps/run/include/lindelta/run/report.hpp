// The load-test report (the paper's Fig. 12 against Fig. 13, in numbers):
// per motor, how measured torque compares with the model torque of the
// commanded motion, how well the path was tracked, and the cycle statistics.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "lindelta/run/lifecycle_report.hpp"
#include "lindelta/run/record.hpp"
#include "lindelta/run/torque_stats.hpp"

namespace lindelta::run {

// Over collected rows (tests; a run gets the same from its logger as it goes).
TorqueComparison compare(const std::vector<CycleRecord>& rows, bool path_only);

struct CycleStats {
  std::uint64_t cycles = 0;
  double latency_p50_us = 0, latency_p99_us = 0, latency_p999_us = 0, latency_max_us = 0, latency_mean_us = 0;
  std::uint64_t overruns = 0, ring_drops = 0, torque_clamped = 0;
  std::uint64_t bus_tx_full = 0, bus_tx_errors = 0, bus_rx_errors = 0, bus_error_frames = 0;
  std::uint64_t unexpected_frames = 0, malformed_frames = 0;
};

struct RunReport {
  std::string trajectory, mode, bus;
  double rate = 0;
  bool completed = false;
  std::string outcome;  // "completed" or the fault
  LifecycleReport lifecycle;  // how the run ended and how each drive stopped
  std::string realtime; // what real-time set-up achieved
  std::string bus_budget;
  std::string bus_log;  // --bus-log FILE ("" without)
  double payload_kg = 0;
  std::string payload_source;  // "--payload", "the trajectory's", "robot.payload"
  // run.csv: which rows (--record), how many reached it, of how many the logger saw.
  std::string record = "all";
  std::uint64_t rows_written = 0, rows_seen = 0;
  TorqueComparison path, motion;
  // Per move of the job (the moves of a move list), with their names.
  std::vector<std::string> move_names;
  std::vector<TorqueComparison> moves;
  CycleStats cycles;
  // --bus sim: who integrated the simulated robot (sim.engine) and how far its
  // loop closures drifted over the run (|rod tip − platform joint|).
  std::string sim_engine;
  double closure_max_m = 0, closure_rms_m = 0, closure_velocity_max = 0;
};

std::string format_report(const RunReport& r);  // text
std::string report_json(const RunReport& r);
// report.txt, report.json, each whole or not at all; throws io::WriteError naming the file.
void write_report_files(const RunReport& r, const std::string& dir);

}  // namespace lindelta::run
