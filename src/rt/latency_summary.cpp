#include "lindelta/rt/latency_summary.hpp"

#include <algorithm>
#include <cmath>

namespace lindelta::rt {

LatencySummary summarize(const LatencyHistogram& h) {
  LatencySummary s;
  s.samples = h.count();
  s.p50_us = static_cast<double>(h.quantile_ns(0.5)) * 1e-3;
  s.p99_us = static_cast<double>(h.quantile_ns(0.99)) * 1e-3;
  s.p999_us = static_cast<double>(h.quantile_ns(0.999)) * 1e-3;
  s.max_us = static_cast<double>(h.max_ns()) * 1e-3;
  return s;
}

LatencySummary summarize_bins(const std::vector<std::uint64_t>& bins_us, std::uint64_t beyond, double max_us) {
  LatencySummary s;
  for (const std::uint64_t n : bins_us) s.samples += n;
  s.samples += beyond;
  s.beyond = beyond;
  s.max_us = max_us;
  const auto quantile = [&](double q) {
    if (s.samples == 0) return 0.0;
    const auto rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(s.samples))));
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < bins_us.size(); ++b) {
      seen += bins_us[b];
      if (seen >= rank) return std::min(static_cast<double>(b + 1), max_us);
    }
    return max_us;  // in the overflow
  };
  s.p50_us = quantile(0.5);
  s.p99_us = quantile(0.99);
  s.p999_us = quantile(0.999);
  return s;
}

}  // namespace lindelta::rt
