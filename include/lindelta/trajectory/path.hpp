// A geometric path of the platform centre: P(s) for s in [0, length()], with
// exact P'(s) = dP/ds, P''(s) and P'''(s). Straight lines between waypoints;
// at a blended corner the path leaves the line `blend` before the waypoint and
// rejoins the next one `blend` after it along a degree-7 polynomial whose P''
// and P''' are zero at both ends: curvature and its rate of change are
// continuous (zero) where it meets the lines, so a time scaling of the path
// has continuous acceleration wherever its speed profile has, and passed at
// constant speed its jerk rises from zero too (docs/motion.md says why this
// shape). s is arc length along the lines and close to it in the blends.
// Set-up path: built once (allocates); eval() is noexcept and allocation-free.
#pragma once
#include <array>
#include <utility>
#include <vector>

#include "lindelta/model/types.hpp"
#include "lindelta/trajectory/motion.hpp"

namespace lindelta {

struct PathPoint {
  Vec3 p = Vec3::Zero(), dp = Vec3::Zero(), ddp = Vec3::Zero(), dddp = Vec3::Zero();  // P, P', P'', P'''
};

// A corner blend: P(τ) = Σ c_k τ^k for τ in [0, T].
struct CornerBlend {
  std::array<Vec3, 8> c = [] {
    std::array<Vec3, 8> z;
    z.fill(Vec3::Zero());
    return z;
  }();
  double T = 0;
  PathPoint at(double tau) const noexcept;
};

class BlendedPath {
 public:
  BlendedPath() = default;
  // points: at least two; blend[k] for each point (ignored at the two ends),
  // limited to half of each adjacent leg. An interior corner needs blend > 0
  // unless the legs are collinear (throws std::invalid_argument otherwise: a
  // sharp corner is a stop, i.e. the end of one path and the start of the next).
  BlendedPath(const std::vector<Vec3>& points, const std::vector<double>& blend);

  double length() const noexcept { return length_; }
  PathPoint eval(double s) const noexcept;  // s clamped to [0, length()]
  // Which leg (points[k] → points[k + 1]) s belongs to: the blend at a corner
  // counts to the leg it ends.
  int leg(double s) const noexcept;
  int legs() const noexcept { return legs_; }
  // Where the pieces start (lines and blends), and which are blends.
  std::vector<double> breaks() const;
  // [start, end] of the piece s is on (a piece starts where the one before ends).
  std::pair<double, double> piece(double s) const noexcept;
  std::vector<bool> blends() const;
  const Vec3& front() const noexcept { return front_; }
  const Vec3& back() const noexcept { return back_; }

 private:
  struct Piece {
    double s0 = 0, len = 0;
    int leg = 0;
    bool line = true;
    Vec3 a = Vec3::Zero(), u = Vec3::Zero();  // line: a + u (s − s0)
    CornerBlend q;                            // blend: q(s − s0)
  };
  std::size_t find(double s) const noexcept;
  std::vector<Piece> pieces_;
  double length_ = 0;
  int legs_ = 0;
  Vec3 front_ = Vec3::Zero(), back_ = Vec3::Zero();
};

}  // namespace lindelta
