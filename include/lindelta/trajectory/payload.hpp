// Which payload a plan or a run uses: the one given on the command line
// (--payload), else the trajectory's own (the paper's load tests name
// 0.1 kg), else the config's robot.payload. The value and where it came from
// are printed and recorded, so a user sees which one held.
#pragma once
#include <optional>

#include "lindelta/trajectory/trajectory.hpp"

namespace lindelta {

struct EffectivePayload {
  double kg = 0;
  const char* source = "";  // "--payload", "the trajectory's", "robot.payload"
};

EffectivePayload effective_payload(std::optional<double> given, const Trajectory& path, double config_payload) noexcept;

}  // namespace lindelta
