// One sample of a platform trajectory: P, Ṗ, P̈ at time t (base frame, SI).
#pragma once
#include "lindelta/model/types.hpp"

namespace lindelta {

struct TrajectoryPoint {
  double t = 0;
  Vec3 p = Vec3::Zero(), v = Vec3::Zero(), a = Vec3::Zero();
};

}  // namespace lindelta
