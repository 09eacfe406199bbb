// What the cycle follows: any Trajectory, sampled at the motion time. A live
// target — moves streamed while the loop runs, a jog — also moves on once per
// cycle, before the cycle samples it (advance). noexcept, allocation-free.
#pragma once
#include "lindelta/trajectory/trajectory.hpp"

namespace lindelta::controller {

class Target : public Trajectory {
 public:
  // The cycle will sample up to `horizon` (motion time [s]) this cycle.
  virtual void advance(double horizon) noexcept = 0;
};

}  // namespace lindelta::controller
