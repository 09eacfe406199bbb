// cyclictest (Debian's rt-tests) as the reference a real-time check compares
// lindelta's own loop with: started as a child process (argument vector, no
// shell), one thread at the given interval for a fixed number of loops, its
// latency histogram read from stdout (`-q -h US`).
#pragma once
#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "lindelta/rt/latency_summary.hpp"
#include "lindelta/error.hpp"

namespace lindelta::rt {

// The summary of cyclictest's `-q -h US` output (one or more threads, their
// counts summed): the "NNNNNN CCCCCC ..." rows before "# Total:", and the
// "# Max Latencies:" and "# Histogram Overflows:" lines. nullopt with `why`
// for text that is not such a histogram.
std::optional<LatencySummary> parse_cyclictest_histogram(std::string_view text, std::string& why);

struct CyclictestOptions {
  std::string program = "cyclictest";  // looked up in PATH
  std::int64_t interval_us = 1000;
  std::uint64_t loops = 1000;
  int priority = 0;        // SCHED_FIFO priority; 0: normal scheduling
  bool mlock = false;      // -m
  int histogram_us = LatencyHistogram::kBins;  // -h: bins up to this many µs
};
std::vector<std::string> cyclictest_args(const CyclictestOptions& o);

// A running cyclictest. finish() reads its output to the end, waits for it
// and returns the summary, or nullopt with `error` (its own message, or how it
// ended). A destructor before finish() kills it.
class Cyclictest {
 public:
  // Throws std::runtime_error if it cannot be started; `missing()` tells
  // whether it is not installed.
  explicit Cyclictest(const CyclictestOptions& o);
  ~Cyclictest();
  Cyclictest(const Cyclictest&) = delete;
  Cyclictest& operator=(const Cyclictest&) = delete;
  // Waits at most `timeout_s` for it to end (then kills it). Once `cancel`
  // is set (a signal handler's flag) it is ended at once: SIGTERM, SIGKILL a
  // second later; nullopt with `error` saying so.
  std::optional<LatencySummary> finish(double timeout_s, std::string& error, const std::atomic<bool>* cancel = nullptr);
  std::string command() const;
  pid_t pid() const noexcept { return pid_; }

 private:
  std::vector<std::string> args_;
  pid_t pid_ = -1;
  int out_ = -1;
};

// cyclictest is not on PATH (install rt-tests).
class CyclictestMissing : public Error {
 public:
  explicit CyclictestMissing(const std::string& what) : Error(ErrorKind::Missing, what) {}
};

}  // namespace lindelta::rt
