// Ruckig called directly, and lindelta's jerk-limited profile (Ruckig inside):
// one program, one Ruckig.
#include <cstdio>

#include <ruckig/ruckig.hpp>

#include "lindelta/trajectory/jerk_limited.hpp"

int main() {
  ruckig::Ruckig<1> otg;
  ruckig::InputParameter<1> in;
  ruckig::Trajectory<1> traj;
  in.current_position = {0.0};
  in.target_position = {0.3};
  in.max_velocity = {1.0};
  in.max_acceleration = {10.0};
  in.max_jerk = {500.0};
  if (otg.calculate(in, traj) != ruckig::Result::Working) return 1;
  const lindelta::SpeedProfile jl = lindelta::jerk_limited_profile(0.3, {1.0, 10.0, 500.0});
  std::printf("own Ruckig %.6f s, lindelta %.6f s\n", traj.get_duration(), jl.duration());
  // The same problem: the same duration.
  const double diff = traj.get_duration() - jl.duration();
  return diff < 1e-9 && diff > -1e-9 ? 0 : 1;
}
