#include "lindelta/control/gains.hpp"

#include <fmt/format.h>

#include <cmath>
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

double crossover(double kp, double kd) noexcept {
  return std::sqrt((kd * kd + std::sqrt(kd * kd * kd * kd + 4 * kp * kp)) / 2);
}

int gains_too_fast_for(const ControlGains& g, double rate) noexcept {
  for (int i = 0; i < 3; ++i)
    if (!(2 * crossover(g.kp[i], g.kd[i]) / rate <= max_delay_phase)) return i;
  return -1;
}

std::string gains_rate_problem(const ControlGains& g, int i, double rate) {
  const double wc = crossover(g.kp[i], g.kd[i]);
  constexpr double deg = 180 / 3.14159265358979323846;
  return fmt::format(
      "with kp {:g} and kd {:g} (axis {}) the CST loop crosses over at {:.0f} rad/s; at {:g} Hz the two-period delay "
      "costs {:.0f}° of phase margin (at most {:.0f}°): lower the gains or raise controller.cycle_rate to at least "
      "{:.0f} Hz",
      g.kp[i], g.kd[i], i + 1, wc, rate, 2 * wc / rate * deg, max_delay_phase * deg, std::ceil(2 * wc / max_delay_phase));
}

}  // namespace lindelta
