// `lindelta_ctrl check-rt`: is this PC fit to run the controller? cyclictest
// (rt-tests) and lindelta's own fixed-rate loop (rt/periodic.hpp, the clock
// the run uses: absolute-time clock_nanosleep, SCHED_FIFO and locked memory
// when permitted) run at the same time, at the same rate, for the same number
// of wake-ups; the table gives both latency summaries and the system facts
// (rt/system_facts.hpp), each with what to change.
#pragma once
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "lindelta/rt/cyclictest.hpp"
#include "lindelta/rt/latency_summary.hpp"
#include "lindelta/rt/system_facts.hpp"

namespace lindelta::rt {

struct RtCheckOptions {
  double duration_s = 10;
  double rate_hz = 1000;
  int priority = 80;                   // SCHED_FIFO, for both, when permitted
  std::string cyclictest = "cyclictest";
  const std::atomic<bool>* cancel = nullptr;  // set by a signal handler: both loops end, cyclictest is ended
};

struct RtCheckResult {
  RtCheckOptions options;
  std::uint64_t wakeups = 0;            // asked of each
  LatencySummary cyclictest, lindelta;  // [µs]
  std::uint64_t overruns = 0;           // lindelta's loop: whole periods missed
  bool fifo = false, memory_locked = false;
  std::string cyclictest_command;
  std::string cyclictest_error;  // it ran but failed (e.g. no permission for its scheduling): lindelta's row alone
  bool cancelled = false;        // options.cancel was set: the figures are of a cut-short check
  std::vector<SystemFact> facts;
  std::vector<std::string> warnings;
};

// Takes about duration_s. Throws CyclictestMissing if cyclictest is not
// installed and std::invalid_argument for a duration or rate out of range;
// cyclictest failing (unprivileged, it cannot set its scheduling) is in
// cyclictest_error, and lindelta's loop and the system facts still are measured.
RtCheckResult check_rt(const RtCheckOptions& o);

// The table, as check-rt prints it.
std::string format_rt_check(const RtCheckResult& r);

}  // namespace lindelta::rt
