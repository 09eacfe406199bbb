// cyclictest's histogram as check-rt reads it, and both latency summaries
// computed the same way: the same wake-ups through lindelta's histogram and
// through cyclictest's bins give the same quantiles.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "lindelta/rt/cyclictest.hpp"
#include "lindelta/rt/latency_summary.hpp"

using namespace lindelta::rt;

namespace {

// As cyclictest 2.4 prints it with -q -h 20000 (rows of empty bins cut here, as they are harmless).
const char* const kOutput =
    "# /dev/cpu_dma_latency set to 0us\n"
    "# Histogram\n"
    "000000 000000\n"
    "000014 000001\n"
    "000020 000004\n"
    "000044 000990\n"
    "000045 000003\n"
    "000954 000001\n"
    "005979 000001\n"
    "# Total: 000001000\n"
    "# Min Latencies: 00014\n"
    "# Avg Latencies: 00044\n"
    "# Max Latencies: 05979\n"
    "# Histogram Overflows: 00000\n"
    "# Histogram Overflow at cycle number:\n"
    "# Thread 0:\n";

TEST(Cyclictest, ParsesTheQuietHistogram) {
  std::string why;
  const auto s = parse_cyclictest_histogram(kOutput, why);
  ASSERT_TRUE(s) << why;
  EXPECT_EQ(s->samples, 1000u);
  EXPECT_EQ(s->p50_us, 45.0);   // the 500th wake-up is in bin 44: 44..45 µs
  EXPECT_EQ(s->p99_us, 45.0);   // the 990th too (5 + 990 = 995 ≥ 990)
  EXPECT_EQ(s->p999_us, 955.0); // the 999th is in bin 954
  EXPECT_EQ(s->max_us, 5979.0); // the worst, exact, never a bin edge above it
  EXPECT_EQ(s->beyond, 0u);
}

TEST(Cyclictest, SumsThreadsAndCountsOverflows) {
  const std::string text =
      "000001 000010 000030\n"
      "000002 000000 000010\n"
      "# Total: 000000010 000000040\n"
      "# Max Latencies: 00002 25000\n"
      "# Histogram Overflows: 00000 00001\n"
      "# Thread 1: 00017\n";
  std::string why;
  const auto s = parse_cyclictest_histogram(text, why);
  ASSERT_TRUE(s) << why;
  EXPECT_EQ(s->samples, 51u);  // 40 + 10 in the bins, 1 beyond
  EXPECT_EQ(s->beyond, 1u);
  EXPECT_EQ(s->p50_us, 2.0);
  EXPECT_EQ(s->max_us, 25000.0);
  EXPECT_EQ(s->p999_us, 25000.0);  // the last one is the overflow: the worst
}

TEST(Cyclictest, RefusesWhatIsNotAHistogram) {
  std::string why;
  EXPECT_FALSE(parse_cyclictest_histogram("", why));
  EXPECT_NE(why.find("no histogram"), std::string::npos) << why;
  EXPECT_FALSE(parse_cyclictest_histogram("Unable to change scheduling policy!\n", why));
  EXPECT_FALSE(parse_cyclictest_histogram("000001 000003\n# Total: 3\n", why));  // no maximum
  EXPECT_NE(why.find("Max Latencies"), std::string::npos) << why;
  EXPECT_FALSE(parse_cyclictest_histogram("000001 000003\n# Max Latencies: x\n", why));
}

TEST(Cyclictest, ArgumentVectorNoShell) {
  CyclictestOptions o;
  o.interval_us = 500;
  o.loops = 4000;
  o.priority = 80;
  o.mlock = true;
  const std::vector<std::string> a = cyclictest_args(o);
  const std::vector<std::string> want{"cyclictest", "-q", "-i", "500", "-l", "4000", "-h", "20000", "-p", "80", "-m"};
  EXPECT_EQ(a, want);
  o.priority = 0;
  o.mlock = false;
  EXPECT_EQ(cyclictest_args(o).size(), 8u);  // normal scheduling: no -p, no -m
}

TEST(Cyclictest, MissingProgramIsNamed) {
  CyclictestOptions o;
  o.program = "lindelta-no-such-cyclictest";
  EXPECT_THROW(Cyclictest{o}, CyclictestMissing);
}

TEST(LatencySummary, BothHistogramsAgreeOnTheSameWakeUps) {
  std::mt19937 rng(7);
  std::lognormal_distribution<double> late(3.5, 1.0);  // µs, a long tail
  LatencyHistogram h;
  std::vector<std::uint64_t> bins(LatencyHistogram::kBins, 0);
  std::uint64_t beyond = 0;
  double max_us = 0;
  for (int i = 0; i < 100000; ++i) {
    const double us = late(rng);
    const auto ns = static_cast<std::int64_t>(us * 1000);
    h.add(ns);
    const auto b = static_cast<std::size_t>(ns / 1000);
    if (b < bins.size()) ++bins[b]; else ++beyond;
    max_us = std::max(max_us, static_cast<double>(ns) * 1e-3);
  }
  const LatencySummary a = summarize(h), b = summarize_bins(bins, beyond, max_us);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_DOUBLE_EQ(a.p50_us, b.p50_us);
  EXPECT_DOUBLE_EQ(a.p99_us, b.p99_us);
  EXPECT_DOUBLE_EQ(a.p999_us, b.p999_us);
  EXPECT_DOUBLE_EQ(a.max_us, b.max_us);
  // The lognormal's own quantiles: median e^3.5 = 33.1 µs, p99 e^(3.5+2.326) = 339 µs (±1 bin, sampling).
  EXPECT_NEAR(a.p50_us, 33.1, 1.5);
  EXPECT_NEAR(a.p99_us, 339, 15);
  EXPECT_LE(a.p50_us, a.p99_us);
  EXPECT_LE(a.p99_us, a.p999_us);
  EXPECT_LE(a.p999_us, a.max_us);
}

}  // namespace
