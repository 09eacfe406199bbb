#include "lindelta/rt/rt_check.hpp"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <thread>

#include "lindelta/rt/periodic.hpp"
#include "lindelta/rt/realtime.hpp"

namespace lindelta::rt {

namespace {

// The loop thread: real-time set-up, then `n` wake-ups once told to go.
struct OwnLoop {
  std::int64_t period_ns = 1'000'000;
  std::uint64_t n = 0;
  int priority = 80;
  std::atomic<int> stage{0};  // 0 setting up, 1 ready, 2 go, 3 give up
  RealtimeReport rt;
  std::unique_ptr<LatencyHistogram> hist = std::make_unique<LatencyHistogram>();
  std::uint64_t overruns = 0;
  const std::atomic<bool>* cancel = nullptr;

  void operator()() {
    rt = make_thread_realtime(priority);
    stage = 1;
    while (stage.load() == 1) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (stage.load() != 2) return;
    PeriodicClock clock(period_ns);
    clock.start(monotonic_ns() + period_ns);
    for (std::uint64_t k = 0; k < n && !(cancel && cancel->load(std::memory_order_relaxed)); ++k) hist->add(clock.wait());
    overruns = clock.overruns();
  }
};

std::string row(const char* name, const LatencySummary& s, const std::string& extra) {
  return fmt::format("  {:<15} {:>9.1f} {:>9.1f} {:>9.1f} {:>9.1f} {:>10}{}\n", name, s.p50_us, s.p99_us, s.p999_us,
                     s.max_us, s.samples, extra);
}

}  // namespace

RtCheckResult check_rt(const RtCheckOptions& o) {
  if (!(o.duration_s >= 0.1 && o.duration_s <= 3600)) throw std::invalid_argument("check-rt: duration must be in [0.1, 3600] s");
  if (!(o.rate_hz >= 1 && o.rate_hz <= 100'000)) throw std::invalid_argument("check-rt: rate must be in [1, 100000] Hz");
  RtCheckResult r;
  r.options = o;
  const auto interval_us = static_cast<std::int64_t>(std::lround(1e6 / o.rate_hz));
  r.wakeups = static_cast<std::uint64_t>(std::llround(o.duration_s * o.rate_hz));
  r.facts = system_facts(o.priority);

  OwnLoop loop;
  loop.period_ns = interval_us * 1000;
  loop.n = r.wakeups;
  loop.priority = o.priority;
  loop.cancel = o.cancel;
  std::thread t(std::ref(loop));
  while (loop.stage.load() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  // cyclictest gets what this process got: the same priority, locked memory.
  CyclictestOptions co;
  co.program = o.cyclictest;
  co.interval_us = interval_us;
  co.loops = r.wakeups;
  co.priority = loop.rt.fifo ? o.priority : 0;
  co.mlock = loop.rt.memory_locked;
  std::unique_ptr<Cyclictest> ct;
  try {
    ct = std::make_unique<Cyclictest>(co);
  } catch (...) {
    loop.stage = 3;
    t.join();
    throw;
  }
  loop.stage = 2;
  std::string error;
  r.cyclictest_command = ct->command();
  const auto theirs = ct->finish(o.duration_s * 2 + 10, error, o.cancel);
  t.join();
  r.cancelled = o.cancel && o.cancel->load();
  if (theirs) r.cyclictest = *theirs;
  else r.cyclictest_error = error;
  r.lindelta = summarize(*loop.hist);
  r.overruns = loop.overruns;
  r.fifo = loop.rt.fifo;
  r.memory_locked = loop.rt.memory_locked;
  r.warnings = loop.rt.warnings;
  return r;
}

std::string format_rt_check(const RtCheckResult& r) {
  const RtCheckOptions& o = r.options;
  std::string s = fmt::format(
      "check-rt: {} wake-ups at {:g} Hz ({:g} s) by cyclictest and by lindelta's loop, at the same time, {}, memory {}\n",
      r.wakeups, o.rate_hz, o.duration_s, r.fifo ? fmt::format("SCHED_FIFO {}", o.priority) : std::string("normal scheduling"),
      r.memory_locked ? "locked" : "not locked");
  s += fmt::format("  cyclictest: {}\n", r.cyclictest_command);
  s += "  lindelta:   rt::PeriodicClock (clock_nanosleep TIMER_ABSTIME, CLOCK_MONOTONIC), the run's loop clock\n";
  for (const std::string& w : r.warnings) s += "  warning: " + w + "\n";
  s += "\nwake-up latency [us]      p50       p99     p99.9       max   wake-ups\n";
  if (r.cyclictest_error.empty())
    s += row("cyclictest", r.cyclictest, r.cyclictest.beyond ? fmt::format("  ({} beyond the histogram)", r.cyclictest.beyond) : "");
  else
    s += fmt::format("  {:<15} did not run: {}\n", "cyclictest", r.cyclictest_error);
  s += row("lindelta loop", r.lindelta, r.overruns ? fmt::format("  ({} periods overrun)", r.overruns) : "");
  const double period_us = 1e6 / o.rate_hz;
  const double worst = std::max(r.cyclictest_error.empty() ? r.cyclictest.max_us : 0.0, r.lindelta.max_us);
  s += fmt::format("  worst {:.0f} us = {:.0f} % of the {:.0f} us period: {}\n", worst, 100 * worst / period_us, period_us,
                   worst < 0.2 * period_us ? "fit for this rate"
                   : worst < period_us    ? "cycles come late; fix what is marked below before running hardware"
                                          : "cycles are missed; not fit for hardware at this rate as it is");
  s += "\nsystem\n";
  for (const SystemFact& f : r.facts) {
    s += fmt::format("  {:<14} {}\n", f.name, f.value);
    s += fmt::format("  {:<14} -> {}\n", "", f.ok ? std::string("nothing to change") : f.change);
  }
  return s;
}

}  // namespace lindelta::rt
