#include "lindelta/control/gains.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace lindelta {

void validate(const ControlGains& g) {
  for (int i = 0; i < 3; ++i) {
    if (!(g.kp[i] > 0 && std::isfinite(g.kp[i])))
      throw std::invalid_argument(fmt::format("control gains: kp[{}] = {} must be finite and > 0", i, g.kp[i]));
    if (!(g.kd[i] > 0 && std::isfinite(g.kd[i])))
      throw std::invalid_argument(fmt::format("control gains: kd[{}] = {} must be finite and > 0", i, g.kd[i]));
  }
}

}  // namespace lindelta
