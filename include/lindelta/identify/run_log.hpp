// What identification reads from a run of `lindelta_ctrl run`: DIR/run.csv
// (one row per cycle; the columns of run/record.hpp, found by name) and, if
// present, the payload or trajectory named in DIR/report.json. Offline code:
// allocates, throws IdentifyError with the file and line at fault.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lindelta/model/types.hpp"

namespace lindelta::identify {

struct LogRow {
  std::uint64_t cycle = 0;
  double t = 0;         // the instant the measured positions describe [s]
  bool motion = false;  // phase approach, path or stop: the drives were moving the robot
  Vec3 d = Vec3::Zero();    // measured slider positions [m]
  Vec3 tau = Vec3::Zero();  // measured motor torques [N·m] (mean over the period before t)
};

struct RunLog {
  std::string path;         // the run.csv read
  double period = 0;        // [s] cycle period, from the t column
  std::vector<LogRow> rows;
  std::string trajectory;   // report.json's "trajectory", "" if absent
  std::optional<double> payload;  // [kg] report.json's "payload_kg", or the payload its trajectory names
  std::optional<double> trajectory_payload;  // [kg] the payload its trajectory names (the paper's load tests)
};

// The columns a log must have (the rest of run.csv is not needed).
extern const char* const required_columns[10];

// `dir` is a run's output folder or the run.csv itself. Missing file or
// columns, malformed or non-finite values, non-increasing time: IdentifyError.
RunLog read_run_log(const std::string& dir);

// The same from text already in memory; `path` names it in messages.
RunLog parse_run_log(const std::string& csv_text, const std::string& path);

}  // namespace lindelta::identify
