#include "lindelta/sim/rail.hpp"

#include <fmt/format.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "lindelta/model/data.hpp"
#include "lindelta/model/kinematics.hpp"

namespace lindelta::sim {

namespace {
double or_default(double v, double fallback) { return std::isnan(v) ? fallback : v; }
}  // namespace

std::array<Rail, 3> resolve_rails(const Robot& machine, const PlantConfig& sim,
                                  const std::array<canopen::AxisConfig, 3>& axes) {
  std::array<Rail, 3> out{};
  for (std::size_t i = 0; i < 3; ++i) {
    const Chain& ch = machine.chain[i];
    const RailConfig& c = sim.rails[i];
    const double home = axes[i].home_offset + axes[i].homing_offset;  // where the configured homing looks
    Rail& r = out[i];
    r.top_low = ch.s.z() < 0;
    r.home_switch = or_default(c.home_switch, home);
    r.limit_low = or_default(c.limit_switches[0], ch.d_min + 0.003);
    r.limit_high = or_default(c.limit_switches[1], ch.d_max - 0.003);
    r.hard_low = or_default(c.hard_stops[0], ch.d_min - 0.005);
    r.hard_high = or_default(c.hard_stops[1], ch.d_max + 0.005);
    r.index = or_default(c.index, home);
    r.bounce = c.bounce;
  }
  return out;
}

RailSensors rail_sensors(const Rail& rail, const canopen::AxisConfig& ax) {
  const double k = ax.polarity / ax.pulley_radius;
  const auto theta = [&](double d) { return k * (d - ax.home_offset); };
  RailSensors s;
  // On between the edge and the top: below it in d if the top is the low end;
  // the polarity decides what that is in θ.
  const bool on_below_d = rail.top_low;
  s.home = {true, theta(rail.home_switch), on_below_d == (ax.polarity < 0)};
  const RailSensors::Switch low{true, theta(rail.limit_low), ax.polarity < 0};    // on for d < limit_low
  const RailSensors::Switch high{true, theta(rail.limit_high), ax.polarity > 0};  // on for d > limit_high
  s.limit_low = ax.polarity > 0 ? low : high;   // limit_low: the one on the negative side of θ
  s.limit_high = ax.polarity > 0 ? high : low;
  s.index_phase = theta(rail.index);
  s.bounce = rail.bounce / ax.pulley_radius;
  const double a = theta(rail.hard_low), b = theta(rail.hard_high);
  s.hard_low = std::min(a, b);
  s.hard_high = std::max(a, b);
  return s;
}

void fit_rails(std::vector<DriveParams>& params, const Robot& machine, const PlantConfig& sim,
               const std::array<canopen::AxisConfig, 3>& axes, bool plant_stops) {
  const std::array<Rail, 3> rails = resolve_rails(machine, sim, axes);
  for (std::size_t i = 0; i < params.size() && i < 3; ++i) {
    params[i].encoder = axes[i].encoder;
    params[i].rail = rail_sensors(rails[i], axes[i]);
    if (plant_stops) params[i].rail.hard_low = params[i].rail.hard_high = 0;
  }
}

Vec3 start_positions(const Robot& machine, const PlantConfig& sim, const Vec3& start_pose) {
  Data data;
  if (sim.start_position) {
    const Vec3 d = *sim.start_position;
    const Status st = joint_state(machine, data, d, Vec3::Zero());
    if (st != Status::Ok)
      throw std::invalid_argument(fmt::format("simulated robot: sim.start_position ({}, {}, {}) m: {}", d[0], d[1], d[2],
                                              to_string(st)));
    return d;
  }
  if (sim.random_start) {
    // A pose anywhere in a box around the start pose, the sliders 20 mm inside their travel.
    std::mt19937 rng(sim.seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < 10000; ++k) {
      const Vec3 p = start_pose + Vec3(0.12 * u(rng), 0.12 * u(rng), 0.08 * u(rng));
      if (inverse_kinematics(machine, data, p) != Status::Ok) continue;
      bool inside = true;
      for (int i = 0; i < 3; ++i)
        inside = inside && data.d[i] > machine.chain[i].d_min + 0.02 && data.d[i] < machine.chain[i].d_max - 0.02;
      if (inside) return data.d;
    }
    throw std::invalid_argument("simulated robot: no random start pose found around the start pose");
  }
  const Status st = inverse_kinematics(machine, data, start_pose);
  if (st != Status::Ok)
    throw std::invalid_argument(fmt::format("simulated robot: start pose ({}, {}, {}) m: {}", start_pose.x(),
                                            start_pose.y(), start_pose.z(), to_string(st)));
  return data.d;
}

}  // namespace lindelta::sim
