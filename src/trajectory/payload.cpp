#include "lindelta/trajectory/payload.hpp"

namespace lindelta {

EffectivePayload effective_payload(std::optional<double> given, const Trajectory& path, double config_payload) noexcept {
  if (given) return {*given, "--payload"};
  if (const auto own = path.payload()) return {*own, "the trajectory's"};
  return {config_payload, "robot.payload"};
}

}  // namespace lindelta
