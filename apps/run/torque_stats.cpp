#include "lindelta/run/torque_stats.hpp"

#include <algorithm>
#include <cmath>

namespace lindelta::run {

bool in_span(Segment p, Span s) noexcept {
  if (s == Span::Path) return p == Segment::Path;
  return p == Segment::Approach || p == Segment::Path || p == Segment::Stop;
}

void TorqueStats::add(const CycleRecord& r) noexcept {
  if (!in_span(r.segment, span_)) return;
  ++n_;
  const double n = static_cast<double>(n_);
  for (int i = 0; i < 3; ++i) {
    const double x = r.tau_model[i], y = r.tau_meas[i], e = y - x, te = r.d_ref[i] - r.d[i];
    // Welford: the deviations from the old and the new means.
    const double dx = x - mean_x_[i], dy = y - mean_y_[i];
    mean_x_[i] += dx / n;
    mean_y_[i] += dy / n;
    m2x_[i] += dx * (x - mean_x_[i]);
    m2y_[i] += dy * (y - mean_y_[i]);
    cxy_[i] += dx * (y - mean_y_[i]);
    sum_e2_[i] += e * e;
    peak_e_[i] = std::max(peak_e_[i], std::abs(e));
    sum_x2_[i] += x * x;
    sum_t2_[i] += te * te;
    peak_t_[i] = std::max(peak_t_[i], std::abs(te));
  }
}

TorqueComparison TorqueStats::result() const noexcept {
  TorqueComparison c;
  c.samples = static_cast<int>(std::min<std::uint64_t>(n_, 2147483647u));
  if (n_ == 0) return c;
  const double n = static_cast<double>(n_);
  for (int i = 0; i < 3; ++i) {
    c.rms_diff[i] = std::sqrt(sum_e2_[i] / n);
    c.peak_diff[i] = peak_e_[i];
    c.rms_model[i] = std::sqrt(sum_x2_[i] / n);
    c.rms_tracking[i] = std::sqrt(sum_t2_[i] / n);
    c.peak_tracking[i] = peak_t_[i];
    c.correlation[i] = (m2x_[i] > 0 && m2y_[i] > 0) ? cxy_[i] / std::sqrt(m2x_[i] * m2y_[i]) : 0.0;
  }
  return c;
}

}  // namespace lindelta::run
