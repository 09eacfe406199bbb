#include "lindelta/trajectory/speed_profile.hpp"

#include <algorithm>

namespace lindelta {

PathState SpeedProfile::at(double time) const noexcept {
  PathState st;
  if (t.empty()) return st;
  if (!(time > 0)) {  // also NaN: the start
    st.s = s.front();
    return st;
  }
  if (time >= t.back()) {
    st.s = s.back();
    return st;
  }
  // The last knot at or before `time`.
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin()) - 1;
  const double h = time - t[k];
  st.j = j[k];
  st.a = a[k] + h * j[k];
  st.v = v[k] + h * (a[k] + 0.5 * h * j[k]);
  st.s = s[k] + h * (v[k] + h * (0.5 * a[k] + h * j[k] / 6.0));
  return st;
}

void SpeedProfile::push(double time, double s_, double v_, double a_, double j_) {
  t.push_back(time);
  s.push_back(s_);
  v.push_back(v_);
  a.push_back(a_);
  j.push_back(j_);
}

}  // namespace lindelta
