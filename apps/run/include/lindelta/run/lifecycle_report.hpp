// The lifecycle's part of the run report: how the run ended (cause, node,
// phase, signal), every transition with its time and whether it timed out,
// and per drive how its stop went (final CiA 402 state, standstill, stop time).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "lindelta/controller/homing_record.hpp"
#include "lindelta/controller/lifecycle.hpp"
#include "lindelta/run/stop_request.hpp"

namespace lindelta::run {

using controller::Lifecycle;

struct DriveStopReport {
  int node = 0;
  bool ever_enabled = false;
  std::string final_state;           // CiA 402 state last reported ("switch on disabled", "fault", ...)
  bool reachable = true;             // sent TPDOs to the end
  bool stopped = false;              // a stop was commanded
  bool standstill = false;           // standstill confirmed
  std::uint64_t stop_cycle = 0, standstill_cycle = 0, final_cycle = 0;
  double stop_time = -1;             // [s] stop command → confirmed standstill (< 0: not reached)
  double disable_time = -1;          // [s] standstill → final state (< 0: not reached)
  double stop_speed = 0, peak_speed = 0;  // [m/s]
};

struct TransitionReport {
  std::string from, to;
  std::uint64_t cycle = 0;
  double t = 0;          // [s] bus time since the run began
  bool timed_out = false;
};

// A homing (run --home, lindelta_ctrl home): each step with its cycle and
// time, and per axis the method and the reference before and after.
struct HomingStepReport {
  std::string step;
  int node = 0;  // 0: every drive
  std::uint64_t cycle = 0;
  double t = 0;  // [s] bus time since the run began
};
struct AxisReferenceReport {
  int node = 0;
  std::string encoder;  // "absolute", "incremental"
  bool homed = false;   // took part
  int method = 0;
  bool before = false, after = false;  // referenced
  double d_before = 0, d_after = 0;    // [m]
};
struct HomingReport {
  bool requested = false, completed = false;
  std::vector<HomingStepReport> steps;
  std::vector<AxisReferenceReport> axes;
  std::array<double, 3> platform{};  // [m] FK after homing (completed)
};

struct LifecycleReport {
  std::string final_state;  // "released", "faulted", "aborted"
  std::string cause;        // "completed", "operator stop", "EMCY", ...
  int node = 0;             // the node that caused it (0: none / not one drive's)
  std::string seen_while;   // where it was seen: "planning", "moving (path)", ...
  std::string signal;       // "SIGTERM", ... ("" if none)
  int later_signals = 0;    // further signals during the stop (never obeyed)
  std::uint64_t seen_cycle = 0, stop_cycle = 0;
  std::vector<TransitionReport> transitions;
  std::array<DriveStopReport, kAxes> drives;
  std::vector<std::string> notes;  // every timeout and anything else that went wrong, in words
  HomingReport homing;
};

// `seen_while`: where the cause was seen in words (the run knows its set-up
// steps); `t0`: bus time at the start of the run.
LifecycleReport make_lifecycle_report(const Lifecycle& lc, const std::string& seen_while, can::Nanos t0);
HomingReport make_homing_report(const controller::HomingRecord& rec, can::Nanos t0);
std::string format_lifecycle(const LifecycleReport& r);  // text lines
std::string lifecycle_json(const LifecycleReport& r);    // one JSON object

}  // namespace lindelta::run
