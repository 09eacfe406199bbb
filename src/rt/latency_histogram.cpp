#include "lindelta/rt/latency_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace lindelta::rt {

void LatencyHistogram::add(std::int64_t ns) noexcept {
  if (ns < 0) ns = 0;
  const std::int64_t bin = std::min<std::int64_t>(ns / 1000, kBins);
  ++bins_[static_cast<std::size_t>(bin)];
  ++count_;
  sum_ += ns;
  max_ = std::max(max_, ns);
}

std::int64_t LatencyHistogram::quantile_ns(double q) const noexcept {
  if (count_ == 0) return 0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[static_cast<std::size_t>(b)];
    if (seen >= std::max<std::uint64_t>(rank, 1)) return std::min<std::int64_t>((b + 1) * 1000LL, max_);
  }
  return max_;
}

std::uint64_t LatencyHistogram::count_between(std::int64_t lo_ns, std::int64_t hi_ns) const noexcept {
  const std::int64_t lo = std::clamp<std::int64_t>(lo_ns / 1000, 0, kBins + 1);
  const std::int64_t hi = std::clamp<std::int64_t>(hi_ns / 1000, 0, kBins + 1);
  std::uint64_t n = 0;
  for (std::int64_t b = lo; b < hi; ++b) n += bins_[static_cast<std::size_t>(b)];
  return n;
}

}  // namespace lindelta::rt
