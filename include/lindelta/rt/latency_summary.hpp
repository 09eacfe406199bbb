// Wake-up latency of a fixed-rate loop as a real-time check reports it: how
// many wake-ups, the 50/99/99.9 % quantiles and the worst, in µs. A quantile
// is the upper edge of its 1 µs bin (never above the worst), the same way for
// lindelta's own histogram (rt/latency_histogram.hpp) and for cyclictest's.
#pragma once
#include <cstdint>
#include <vector>

#include "lindelta/rt/latency_histogram.hpp"

namespace lindelta::rt {

struct LatencySummary {
  std::uint64_t samples = 0;
  double p50_us = 0, p99_us = 0, p999_us = 0, max_us = 0;
  std::uint64_t beyond = 0;  // wake-ups later than the histogram's last bin (counted, in max only)
};

LatencySummary summarize(const LatencyHistogram& h);

// From counts per 1 µs bin (bins_us[b]: wake-ups b..b+1 µs late), wake-ups
// beyond the last bin, and the worst [µs].
LatencySummary summarize_bins(const std::vector<std::uint64_t>& bins_us, std::uint64_t beyond, double max_us);

}  // namespace lindelta::rt
