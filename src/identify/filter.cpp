#include "lindelta/identify/filter.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include "lindelta/identify/error.hpp"

namespace lindelta::identify {
namespace {

using Complex = std::complex<double>;

// Coefficients of Π (x − r_k), highest power first (numpy.poly).
std::vector<Complex> poly(const std::vector<Complex>& roots) {
  std::vector<Complex> c{1.0};
  for (const Complex& r : roots) {
    c.push_back(0.0);
    for (std::size_t k = c.size() - 1; k > 0; --k) c[k] -= r * c[k - 1];
  }
  return c;
}

}  // namespace

IirFilter butterworth_lowpass(int order, double cutoff_hz, double rate_hz) {
  if (order < 1 || order > 8) throw IdentifyError("Butterworth filter: order must be 1..8 (got " + std::to_string(order) + ")");
  if (!(rate_hz > 0) || !(cutoff_hz > 0) || !(cutoff_hz < 0.5 * rate_hz))
    throw IdentifyError("Butterworth filter: cutoff " + std::to_string(cutoff_hz) +
                        " Hz must lie between 0 and half the sample rate " + std::to_string(rate_hz) + " Hz");
  const int N = order;
  // Analog prototype poles (buttap), pre-warped to the cutoff (fs = 2 as in scipy).
  const double wn = cutoff_hz / (0.5 * rate_hz);
  const double warped = 4.0 * std::tan(std::numbers::pi * wn / 2.0);
  std::vector<Complex> p;
  for (int m = -N + 1; m < N; m += 2) p.push_back(-warped * std::exp(Complex(0, std::numbers::pi * m / (2.0 * N))));
  // Bilinear transform: s = 2 fs (z − 1)/(z + 1) with fs = 2; zeros at z = −1.
  Complex gain = std::pow(warped, N);
  std::vector<Complex> pz, zz(static_cast<std::size_t>(N), Complex(-1.0));
  Complex den = 1.0;
  for (const Complex& pk : p) {
    pz.push_back((4.0 + pk) / (4.0 - pk));
    den *= 4.0 - pk;
  }
  gain /= den;
  const std::vector<Complex> b = poly(zz), a = poly(pz);
  IirFilter f;
  for (const Complex& c : b) f.b.push_back((gain * c).real());
  for (const Complex& c : a) f.a.push_back(c.real());
  return f;
}

std::vector<double> lfilter(const IirFilter& f, const std::vector<double>& x, std::vector<double> z) {
  const std::size_t n = std::max(f.a.size(), f.b.size());
  std::vector<double> b(f.b), a(f.a);
  b.resize(n, 0.0);
  a.resize(n, 0.0);
  z.resize(n - 1, 0.0);
  std::vector<double> y(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double yk = b[0] * x[k] + (n > 1 ? z[0] : 0.0);
    for (std::size_t j = 1; j + 1 < n; ++j) z[j - 1] = b[j] * x[k] - a[j] * yk + z[j];
    if (n > 1) z[n - 2] = b[n - 1] * x[k] - a[n - 1] * yk;
    y[k] = yk;
  }
  return y;
}

std::vector<double> lfilter_zi(const IirFilter& f) {
  const std::size_t n = std::max(f.a.size(), f.b.size());
  if (n < 2) return {};
  std::vector<double> b(f.b), a(f.a);
  b.resize(n, 0.0);
  a.resize(n, 0.0);
  // (I − Aᵀ) zi = b[1:] − a[1:] b[0], A the companion matrix of a (first row −a[1:]).
  const int m = static_cast<int>(n - 1);
  Eigen::MatrixXd IminusA = Eigen::MatrixXd::Identity(m, m);
  Eigen::VectorXd B(m);
  for (int i = 0; i < m; ++i) {
    IminusA(i, 0) += a[static_cast<std::size_t>(i) + 1];
    if (i + 1 < m) IminusA(i, i + 1) -= 1.0;
    B[i] = b[static_cast<std::size_t>(i) + 1] - a[static_cast<std::size_t>(i) + 1] * b[0];
  }
  const Eigen::VectorXd zi = IminusA.partialPivLu().solve(B);
  return {zi.data(), zi.data() + m};
}

std::size_t filtfilt_padlen(const IirFilter& f) noexcept { return 3 * std::max(f.a.size(), f.b.size()); }

std::vector<double> filtfilt(const IirFilter& f, const std::vector<double>& x) {
  const std::size_t pad = filtfilt_padlen(f);
  if (x.size() <= pad)
    throw IdentifyError("zero-phase filter: " + std::to_string(x.size()) + " samples, needs more than " +
                        std::to_string(pad));
  // Odd extension: 2 x[0] − x[pad..1], x, 2 x[n−1] − x[n−2..n−pad−1].
  const std::size_t n = x.size();
  std::vector<double> ext;
  ext.reserve(n + 2 * pad);
  for (std::size_t k = pad; k >= 1; --k) ext.push_back(2.0 * x[0] - x[k]);
  ext.insert(ext.end(), x.begin(), x.end());
  for (std::size_t k = 2; k <= pad + 1; ++k) ext.push_back(2.0 * x[n - 1] - x[n - k]);
  const std::vector<double> zi = lfilter_zi(f);
  const auto scaled = [&](double s) {
    std::vector<double> z(zi);
    for (double& v : z) v *= s;
    return z;
  };
  std::vector<double> y = lfilter(f, ext, scaled(ext.front()));
  std::reverse(y.begin(), y.end());
  y = lfilter(f, y, scaled(y.front()));
  std::reverse(y.begin(), y.end());
  return {y.begin() + static_cast<std::ptrdiff_t>(pad), y.end() - static_cast<std::ptrdiff_t>(pad)};
}

}  // namespace lindelta::identify
