// How fast a path is travelled: s(t) from rest at s = 0 to rest at s = length,
// piecewise cubic in t (constant s⃛ on each piece: zero for the time-optimal
// scaling, whose s̈ is piecewise constant; Ruckig's seven phases for the
// jerk-limited one). at() is noexcept and allocation-free.
#pragma once
#include <vector>

namespace lindelta {

struct PathState {
  double s = 0, v = 0, a = 0, j = 0;  // s, ṡ, s̈, s⃛
};

struct SpeedProfile {
  // Knot k: time t[k] and the state (s, ṡ, s̈) there; jerk j[k] holds on
  // [t[k], t[k + 1]). t[0] = 0, v[0] = v.back() = 0.
  std::vector<double> t, s, v, a, j;

  double duration() const noexcept { return t.empty() ? 0.0 : t.back(); }
  double length() const noexcept { return s.empty() ? 0.0 : s.back(); }
  // At rest (a = 0) at s = 0 for t <= 0 and at the end for t >= duration().
  PathState at(double time) const noexcept;
  // Appends a knot; the piece from the previous knot is what its state and jerk imply.
  void push(double time, double s_, double v_, double a_, double j_);
};

}  // namespace lindelta
