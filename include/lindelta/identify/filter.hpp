// Zero-phase low-pass filtering of logged signals: a digital Butterworth
// filter run forward and backward. The conventions are scipy.signal's
// (butter, lfilter_zi, filtfilt with its defaults), so results can be checked
// against it. Offline code: allocates, throws IdentifyError.
#pragma once
#include <cstddef>
#include <vector>

namespace lindelta::identify {

// y[n] = Σ b_k x[n−k] − Σ_{k≥1} a_k y[n−k], a[0] = 1.
struct IirFilter {
  std::vector<double> b, a;
};

// scipy.signal.butter(order, cutoff_hz / (rate_hz / 2)): the bilinear
// transform of the analog Butterworth prototype, frequency pre-warped.
// Needs 1 ≤ order ≤ 8 and 0 < cutoff_hz < rate_hz / 2.
IirFilter butterworth_lowpass(int order, double cutoff_hz, double rate_hz);

// One pass in transposed direct form II from state zi (size max(len a, len b) − 1).
std::vector<double> lfilter(const IirFilter& f, const std::vector<double>& x, std::vector<double> zi);

// The state for which a constant input of 1 gives a constant output (scipy.signal.lfilter_zi).
std::vector<double> lfilter_zi(const IirFilter& f);

// Samples added at each end by filtfilt: 3·max(len a, len b).
std::size_t filtfilt_padlen(const IirFilter& f) noexcept;

// scipy.signal.filtfilt(b, a, x): odd extension by padlen at both ends,
// forward and backward passes from steady-state initial conditions.
// x must be longer than filtfilt_padlen(f).
std::vector<double> filtfilt(const IirFilter& f, const std::vector<double>& x);

}  // namespace lindelta::identify
