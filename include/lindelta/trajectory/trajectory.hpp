// A platform trajectory: the position, velocity and acceleration of P at any
// time t in [0, duration()], and the payload it carries if it names one. The
// paper's paths, the moves and anything a user writes implement it; the motion
// check, the cycle and the run take any of them.
//
// sample() runs in the fixed-rate loop: noexcept, allocation-free, lock-free.
// Outside [0, duration()] it returns the nearest end state (at rest only if the
// trajectory starts or ends at rest).
#pragma once
#include <optional>
#include <string>
#include <string_view>

#include "lindelta/trajectory/point.hpp"

namespace lindelta {

// A trajectory that repeats itself (a job of N identical cycles): for t in
// [first, first + period) and 0 < k < count, sampling at t + k·period gives
// what sampling at t gives. A checker that samples every 1/rate may then check
// one period for all of them when period·rate is whole. count 0: no repetition.
struct Repetition {
  double first = 0, period = 0;
  long count = 0;
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual double duration() const noexcept = 0;                  // [s]
  virtual TrajectoryPoint sample(double t) const noexcept = 0;    // pt.t = t
  // [kg] the payload this trajectory is defined for (the paper's load tests:
  // 0.1 kg), nullopt if it names none (then the config's robot.payload holds).
  virtual std::optional<double> payload() const noexcept { return std::nullopt; }
  virtual std::string_view name() const noexcept { return "trajectory"; }
  // For messages (set-up path, may allocate): which part of the trajectory is
  // at time t, e.g. "move 3 (to [0.1, 0, -0.9])"; empty if it has no parts.
  virtual std::string part(double /*t*/) const { return {}; }
  // Numbered parts (the moves of a move list), for the run's report per
  // part: how many, which is under way at t (noexcept: the cycle records it;
  // -1 for none), and a name for messages.
  virtual int parts() const noexcept { return 0; }
  virtual int part_at(double /*t*/) const noexcept { return -1; }
  virtual std::string part_name(int /*index*/) const { return {}; }
  // Parts and their names are per period of a repeating trajectory: part_at
  // is then the same in every repetition, and repetition_at(t) (0-based, -1
  // outside them) tells which one t is in.
  virtual Repetition repetition() const noexcept { return {}; }
  virtual long repetition_at(double /*t*/) const noexcept { return -1; }
};

}  // namespace lindelta
