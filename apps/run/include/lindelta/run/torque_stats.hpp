// The report's torque and tracking statistics, computed as the rows go by
// (the logger thread feeds every row): memory does not grow with the run.
// Per motor: RMS and peak of measured − model torque, RMS of the model
// torque, the Pearson correlation of measured with model (Welford's
// co-moments, stable over 10⁶ rows of nearly constant torque), and RMS and
// peak of the tracking error |d_ref − d|.
#pragma once
#include <array>
#include <cstdint>

#include "lindelta/run/record.hpp"

namespace lindelta::run {

struct TorqueComparison {
  int samples = 0;
  std::array<double, 3> rms_diff{}, peak_diff{}, correlation{}, rms_model{};
  std::array<double, 3> rms_tracking{}, peak_tracking{};  // |d_ref − d| [m]
};

// Which rows a comparison takes: only the path, or the whole commanded motion
// (approach, path, stop).
enum class Span : std::uint8_t { Path, Motion };
bool in_span(Segment p, Span s) noexcept;

class TorqueStats {
 public:
  explicit TorqueStats(Span s = Span::Motion) noexcept : span_(s) {}
  void add(const CycleRecord& r) noexcept;  // ignores rows outside the span
  TorqueComparison result() const noexcept;

 private:
  Span span_;
  std::uint64_t n_ = 0;
  std::array<double, 3> mean_x_{}, mean_y_{}, m2x_{}, m2y_{}, cxy_{};  // x model, y measured
  std::array<double, 3> sum_e2_{}, peak_e_{}, sum_x2_{}, sum_t2_{}, peak_t_{};
};

}  // namespace lindelta::run
