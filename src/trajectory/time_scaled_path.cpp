#include "lindelta/trajectory/time_scaled_path.hpp"

#include <stdexcept>

namespace lindelta {

TimeScaledPath::TimeScaledPath(std::shared_ptr<const BlendedPath> path, SpeedProfile profile,
                               std::optional<double> payload, std::string name)
    : path_(std::move(path)), profile_(std::move(profile)), payload_(payload), name_(std::move(name)) {
  if (!path_) throw std::invalid_argument("TimeScaledPath: no path");
}

TrajectoryPoint TimeScaledPath::sample(double t) const noexcept {
  const PathState st = profile_.at(t);
  const PathPoint pp = path_->eval(st.s);
  TrajectoryPoint pt;
  pt.t = t;
  pt.p = pp.p;
  pt.v = pp.dp * st.v;
  pt.a = pp.dp * st.a + pp.ddp * (st.v * st.v);
  return pt;
}

}  // namespace lindelta
