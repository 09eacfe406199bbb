// Wake-up latency statistics without allocation in the cycle: 1 µs bins up
// to 20 ms, then an overflow bin; quantiles read from the bins.
#pragma once
#include <array>
#include <cstdint>

namespace lindelta::rt {

class LatencyHistogram {
 public:
  static constexpr int kBins = 20000;  // 1 µs each
  void add(std::int64_t ns) noexcept;
  std::uint64_t count() const noexcept { return count_; }
  std::int64_t max_ns() const noexcept { return max_; }
  double mean_ns() const noexcept { return count_ ? static_cast<double>(sum_) / count_ : 0.0; }
  // Upper edge of the bin holding quantile q (0..1), in ns; max for the overflow.
  std::int64_t quantile_ns(double q) const noexcept;
  // How many wake-ups took [lo_ns, hi_ns) (rounded to the 1 µs bins); hi past 20 ms includes the overflow.
  std::uint64_t count_between(std::int64_t lo_ns, std::int64_t hi_ns) const noexcept;

 private:
  std::array<std::uint32_t, kBins + 1> bins_{};
  std::uint64_t count_ = 0;
  std::int64_t sum_ = 0, max_ = 0;
};

}  // namespace lindelta::rt
