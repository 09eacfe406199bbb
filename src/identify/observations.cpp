#include "lindelta/identify/observations.hpp"

#include <fmt/format.h>

#include <cmath>

#include "lindelta/identify/error.hpp"
#include "lindelta/identify/filter.hpp"

namespace lindelta::identify {
namespace {

struct Span {
  std::size_t first = 0, count = 0;
};

std::vector<Span> motion_spans(const RunLog& log) {
  std::vector<Span> out;
  for (std::size_t k = 0; k < log.rows.size(); ++k) {
    const LogRow& r = log.rows[k];
    if (!r.motion) continue;
    if (!out.empty() && out.back().first + out.back().count == k && log.rows[k - 1].cycle + 1 == r.cycle)
      ++out.back().count;
    else
      out.push_back({k, 1});
  }
  return out;
}

}  // namespace

std::size_t stride_rows(const FilterOptions& opt, double period) noexcept {
  if (opt.stride > 0) return static_cast<std::size_t>(opt.stride);
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(1.0 / (2.0 * opt.cutoff_hz * period))));
}

std::size_t edge_rows(const FilterOptions& opt, double period) noexcept {
  return static_cast<std::size_t>(std::ceil(std::max(0.0, opt.edge) / period)) + 1;
}

std::vector<Stretch> motion_states(const RunLog& log, const FilterOptions& opt) {
  const double T = log.period;
  if (opt.stride < 0) throw IdentifyError(fmt::format("stride {} must be at least 1 (0: automatic)", opt.stride));
  if (!(opt.torque_lag >= 0 && opt.torque_lag <= 1))
    throw IdentifyError(fmt::format("torque lag {} must lie in [0, 1] periods", opt.torque_lag));
  const IirFilter filter = butterworth_lowpass(opt.order, opt.state_cutoff_hz, 1.0 / T);
  const std::size_t needed = std::max(filtfilt_padlen(filter) + 3, 2 * edge_rows(opt, T) + 3);
  std::vector<Stretch> out;
  std::size_t motion_rows = 0, longest = 0;
  for (const Span& s : motion_spans(log)) {
    motion_rows += s.count;
    longest = std::max(longest, s.count);
    if (s.count < needed) continue;
    std::vector<double> x(s.count);
    std::array<std::vector<double>, 3> d;
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t k = 0; k < s.count; ++k) x[k] = log.rows[s.first + k].d[static_cast<int>(i)];
      d[i] = filtfilt(filter, x);
    }
    // State at row k from central differences of the filtered positions.
    const auto state = [&](std::size_t k, Vec3& p, Vec3& v, Vec3& a) {
      for (std::size_t i = 0; i < 3; ++i) {
        const std::vector<double>& y = d[i];
        const int j = static_cast<int>(i);
        p[j] = y[k];
        v[j] = (y[k + 1] - y[k - 1]) / (2 * T);
        a[j] = (y[k + 1] - 2 * y[k] + y[k - 1]) / (T * T);
      }
    };
    const double w = opt.torque_lag;
    Stretch st;
    st.reserve(s.count);
    for (std::size_t k = 2; k + 1 < s.count; ++k) {
      Observation o;
      Vec3 p0, v0, a0, p1, v1, a1;
      state(k, p1, v1, a1);
      state(k - 1, p0, v0, a0);
      o.t = log.rows[s.first + k].t - w * T;
      o.d = (1 - w) * p1 + w * p0;
      o.d_dot = (1 - w) * v1 + w * v0;
      o.d_ddot = (1 - w) * a1 + w * a0;
      o.tau = log.rows[s.first + k].tau;
      st.push_back(o);
    }
    out.push_back(std::move(st));
  }
  if (out.empty()) {
    if (motion_rows == 0)
      throw IdentifyError(fmt::format("{}: no motion rows (phase approach, path or stop): the robot did not move", log.path));
    throw IdentifyError(fmt::format("{}: too few samples: the longest stretch of motion has {} rows, the filter needs {} "
                                    "({} Hz cut-off, {:.2f} s edges)",
                                    log.path, longest, needed, opt.state_cutoff_hz, opt.edge));
  }
  return out;
}

}  // namespace lindelta::identify
