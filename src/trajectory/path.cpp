#include "lindelta/trajectory/path.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lindelta {

namespace {

// Arc length of a blend over [0, T] (composite Simpson, 64 intervals).
double arc_length(const CornerBlend& q) {
  const int n = 64;
  const double h = q.T / n;
  double sum = 0;
  for (int k = 0; k <= n; ++k) {
    const double w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
    sum += w * q.at(k * h).dp.norm();
  }
  return sum * h / 3;
}

// The corner blend from a (slope u1) to b (slope u2) over [0, T]: the degree-7
// polynomial with P'' = P''' = 0 at both ends. In σ = τ / T,
// P = a + T u1 σ + Σ_{k=4..7} e_k σ^k, the e_k solving the four end conditions
// for D = b − a − T u1 and E = T (u2 − u1).
CornerBlend septic_blend(const Vec3& a, const Vec3& b, const Vec3& u1, const Vec3& u2, double T) {
  const Vec3 D = b - a - T * u1, E = T * (u2 - u1);
  CornerBlend q;
  q.T = T;
  q.c[0] = a;
  q.c[1] = u1;
  q.c[4] = (35 * D - 15 * E) / std::pow(T, 4);
  q.c[5] = (-84 * D + 39 * E) / std::pow(T, 5);
  q.c[6] = (70 * D - 34 * E) / std::pow(T, 6);
  q.c[7] = (-20 * D + 10 * E) / std::pow(T, 7);
  return q;
}

// The corner blend from V − r u1 (direction u1) to V + r u2 (direction u2),
// its parameter interval equal to its arc length (the fixed point
// L = arc_length(L), reached in a few steps).
CornerBlend corner_blend(const Vec3& V, const Vec3& u1, const Vec3& u2, double r) {
  const Vec3 a = V - r * u1, b = V + r * u2;
  double L = 2 * r;
  CornerBlend q = septic_blend(a, b, u1, u2, L);
  for (int it = 0; it < 8; ++it) {
    L = arc_length(q);
    q = septic_blend(a, b, u1, u2, L);
  }
  return q;
}

}  // namespace

PathPoint CornerBlend::at(double tau) const noexcept {
  const double t = std::clamp(tau, 0.0, T);
  PathPoint out;
  // Horner for P and its first three derivatives.
  out.p = c[7];
  out.dp = 7 * c[7];
  out.ddp = 42 * c[7];
  out.dddp = 210 * c[7];
  for (int k = 6; k >= 0; --k) {
    const auto i = static_cast<std::size_t>(k);
    out.p = out.p * t + c[i];
    if (k >= 1) out.dp = out.dp * t + static_cast<double>(k) * c[i];
    if (k >= 2) out.ddp = out.ddp * t + static_cast<double>(k * (k - 1)) * c[i];
    if (k >= 3) out.dddp = out.dddp * t + static_cast<double>(k * (k - 1) * (k - 2)) * c[i];
  }
  return out;
}

BlendedPath::BlendedPath(const std::vector<Vec3>& pts, const std::vector<double>& blend) {
  const std::size_t n = pts.size();
  if (n < 2) throw std::invalid_argument("a path needs at least two points");
  if (blend.size() != n) throw std::invalid_argument("one blend radius per point");
  std::vector<double> len(n - 1);
  std::vector<Vec3> dir(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    if (!pts[k].allFinite() || !pts[k + 1].allFinite()) throw std::invalid_argument("a path point is not finite");
    len[k] = (pts[k + 1] - pts[k]).norm();
    if (!(len[k] > 1e-9))
      throw std::invalid_argument(fmt::format("points {} and {} coincide", k + 1, k + 2));
    dir[k] = (pts[k + 1] - pts[k]) / len[k];
  }
  // Blend radius at each interior corner (0: collinear, no blend needed).
  std::vector<double> r(n, 0.0);
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double c = dir[k - 1].dot(dir[k]);
    if (c > 1 - 1e-12) continue;
    if (c < -1 + 1e-6)
      throw std::invalid_argument(fmt::format("point {}: the path reverses there; a reversal needs a stop", k + 1));
    if (!(blend[k] > 0))
      throw std::invalid_argument(fmt::format("point {}: a corner without a blend radius needs a stop", k + 1));
    r[k] = std::min({blend[k], 0.5 * len[k - 1], 0.5 * len[k]});
  }
  double s = 0;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    // Line from after corner k's blend to before corner k+1's blend.
    Piece line;
    line.s0 = s;
    line.leg = static_cast<int>(k);
    line.a = pts[k] + r[k] * dir[k];
    line.u = dir[k];
    line.len = len[k] - r[k] - r[k + 1];
    if (line.len > 1e-12) {
      pieces_.push_back(line);
      s += line.len;
    }
    if (k + 2 < n && r[k + 1] > 0) {
      Piece b;
      b.s0 = s;
      b.leg = static_cast<int>(k);
      b.line = false;
      b.q = corner_blend(pts[k + 1], dir[k], dir[k + 1], r[k + 1]);
      b.len = b.q.T;
      pieces_.push_back(b);
      s += b.len;
    }
  }
  length_ = s;
  legs_ = static_cast<int>(n - 1);
  front_ = pts.front();
  back_ = pts.back();
}

std::size_t BlendedPath::find(double s) const noexcept {
  // The last piece starting at or before s.
  std::size_t lo = 0, hi = pieces_.size();
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    if (pieces_[mid].s0 <= s) lo = mid; else hi = mid;
  }
  return lo;
}

PathPoint BlendedPath::eval(double s) const noexcept {
  PathPoint out;
  if (pieces_.empty()) return out;
  s = std::clamp(s, 0.0, length_);
  const Piece& pc = pieces_[find(s)];
  const double ds = std::min(s - pc.s0, pc.len);
  if (!pc.line) return pc.q.at(ds);
  out.p = pc.a + ds * pc.u;
  out.dp = pc.u;
  return out;
}

std::pair<double, double> BlendedPath::piece(double s) const noexcept {
  if (pieces_.empty()) return {0.0, 0.0};
  const Piece& pc = pieces_[find(std::clamp(s, 0.0, length_))];
  return {pc.s0, pc.s0 + pc.len};
}

std::vector<double> BlendedPath::breaks() const {
  std::vector<double> b;
  for (const Piece& p : pieces_) b.push_back(p.s0);
  return b;
}

std::vector<bool> BlendedPath::blends() const {
  std::vector<bool> b;
  for (const Piece& p : pieces_) b.push_back(!p.line);
  return b;
}

int BlendedPath::leg(double s) const noexcept {
  return pieces_.empty() ? 0 : pieces_[find(std::clamp(s, 0.0, length_))].leg;
}

}  // namespace lindelta
