// Soak: a whole run (run::run, the loop and logger thread lindelta_ctrl uses)
// of more than 10⁶ cycles on the simulated robot, unpaced: 2,250 pick-and-place
// cycles, the robot moving all the time. Between cycle 10⁴ and cycle 10⁶ the
// resident set grows by less than 1 MB and the control thread allocates
// nothing (every operator new and malloc counted), and the log's growth rate
// was announced before the drives were enabled.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "support/count_allocations.hpp"
#include "lindelta/config/load.hpp"
#include "lindelta/control/motion_check.hpp"
#include "lindelta/run/run.hpp"
#include "lindelta/trajectory/moves.hpp"

using namespace lindelta;

namespace {

// VmRSS of this process [kB] from /proc/self/status; open/read into a stack
// buffer, so sampling it inside the cycle hook allocates nothing. -1 if absent.
long resident_kb() {
  char buf[4096];
  const int fd = ::open("/proc/self/status", O_RDONLY);
  if (fd < 0) return -1;
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  if (n <= 0) return -1;
  buf[n] = '\0';
  const char* p = std::strstr(buf, "VmRSS:");
  return p ? std::strtol(p + 6, nullptr, 10) : -1;
}

constexpr std::uint64_t kFrom = 10'000, kTo = 1'000'000;

struct Sample {
  std::uint64_t cycle = 0;
  long rss_kb = -1;
  std::size_t allocations = 0;  // by the control thread, since it started
  std::size_t process_allocations = 0;  // by every thread (the logger's too)
};

TEST(Soak, MillionCyclesFlatMemoryNoAllocationInTheCycle) {
  ASSERT_GT(resident_kb(), 0) << "no VmRSS in /proc/self/status";
  const lindelta::Setup setup = load_setup(std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml");
  const ControllerConfig& cfg = setup.config;
  PickPlace pp;
  pp.pick = Vec3(0.1, 0, -0.98);
  pp.place = Vec3(-0.1, 0.05, -0.98);
  pp.cycles = 2250;  // ≈ 1,005 s of motion at 1 kHz
  MovePlanOptions mo;
  mo.limits = motion_limits(cfg);
  mo.check_rate = cfg.cycle_rate;
  const std::vector<Move> moves = pick_place_moves(pp);

  run::RunOptions opt;
  opt.job = run::Job{"pick-place soak", std::nullopt, [&](const Robot& robot, const Vec3& P0) {
                       std::vector<Move> m{{pp.pick, 0, 0, 0}};
                       m.insert(m.end(), moves.begin(), moves.end());
                       return std::make_shared<const MovePlan>(plan_moves(robot, P0, m, mo));
                     }};
  opt.bus = "sim";
  opt.pace = false;
  opt.realtime = false;  // no SCHED_FIFO for a busy loop on a shared machine
  opt.out_dir = ::testing::TempDir() + "/soak";
  std::string why;
  opt.record = *run::parse_record_choice("every=1000", why);
  std::vector<std::string> info;
  bool enabled = false;
  opt.info = [&](const std::string& s) {
    if (!enabled) info.push_back(s);
  };
  std::vector<Sample> samples;
  samples.reserve(16);
  opt.hooks.on_cycle = [&](const run::CycleView& v) {
    enabled = enabled || v.state == run::LifecycleState::Enabling;
    if (v.cycle == kFrom || v.cycle == 100'000 || v.cycle == 500'000 || v.cycle == kTo) {
      const std::size_t a = test::thread_allocation_count();  // before reading: the read allocates nothing anyway
      const std::size_t all = test::allocation_count();
      samples.push_back({v.cycle, resident_kb(), a, all});
    }
  };
  const run::RunResult r = run::run(setup, opt);

  EXPECT_TRUE(r.completed) << r.error;
  EXPECT_GE(r.report.cycles.cycles, kTo + 1000);
  EXPECT_EQ(r.report.cycles.ring_drops, 0u);
  ASSERT_EQ(samples.size(), 4u);
  const Sample& a = samples.front();
  const Sample& b = samples.back();
  for (const Sample& s : samples)
    std::printf("cycle %8llu: VmRSS %ld kB, control-thread allocations so far %zu\n",
                static_cast<unsigned long long>(s.cycle), s.rss_kb, s.allocations);
  std::printf("RSS growth %ld kB between cycle %llu and %llu; %zu allocations in the cycle, %zu in the whole process; "
              "%llu cycles, %llu rows written\n",
              b.rss_kb - a.rss_kb, static_cast<unsigned long long>(a.cycle), static_cast<unsigned long long>(b.cycle),
              b.allocations - a.allocations, b.process_allocations - a.process_allocations,
              static_cast<unsigned long long>(r.report.cycles.cycles),
              static_cast<unsigned long long>(r.report.rows_written));
  EXPECT_LT(b.rss_kb - a.rss_kb, 1024) << "resident set grew with the run";
  EXPECT_EQ(b.allocations - a.allocations, 0u) << "allocations in the cycle";
  // --record every=1000: one row per 1000 cycles, every row seen by the report.
  EXPECT_NEAR(static_cast<double>(r.report.rows_written), static_cast<double>(r.report.rows_seen) / 1000.0, 2.0);
  // The log's growth rate is printed before the drives are enabled: one row of
  // ~270 B per second at every=1000 (it once printed "0 kB/s").
  const std::string rate = "grows about " + std::to_string(run::RecordLogger::typical_row_bytes()) + " B/s";
  std::string line;
  for (const std::string& s : info)
    if (s.find("grows about") != std::string::npos) line = s;
  std::printf("%s\n", line.c_str());
  EXPECT_NE(line.find(rate), std::string::npos) << "expected '" << rate << "' before enabling, got '" << line << "'";
}

}  // namespace
