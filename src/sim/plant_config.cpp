#include "lindelta/sim/plant_config.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace lindelta::sim {

std::string_view to_string(Engine e) noexcept { return e == Engine::Pinocchio ? "pinocchio" : "lindelta"; }

void validate(const PlantConfig& c) {
  const auto bad = [](const std::string& what) { throw std::invalid_argument("simulated robot: " + what); };
  if (!(c.mass_mismatch > -1 && std::isfinite(c.mass_mismatch)))
    bad(fmt::format("mass_mismatch {} must be finite and > -1", c.mass_mismatch));
  if (!(c.friction_coulomb >= 0 && std::isfinite(c.friction_coulomb)))
    bad(fmt::format("friction_coulomb {} must be finite and >= 0", c.friction_coulomb));
  if (!(c.friction_viscous >= 0 && std::isfinite(c.friction_viscous)))
    bad(fmt::format("friction_viscous {} must be finite and >= 0", c.friction_viscous));
  if (!(c.torque_noise >= 0 && std::isfinite(c.torque_noise)))
    bad(fmt::format("torque_noise {} must be finite and >= 0", c.torque_noise));
  if (c.substeps < 1 || c.substeps > 1000) bad(fmt::format("substeps {} must be 1..1000", c.substeps));
  if (c.start_position && !c.start_position->allFinite()) bad("start_position must be finite");
  for (std::size_t i = 0; i < c.rails.size(); ++i) {
    const RailConfig& r = c.rails[i];
    if (!(r.bounce >= 0 && std::isfinite(r.bounce))) bad(fmt::format("rails[{}].bounce {} must be >= 0", i, r.bounce));
    for (const auto& pair : {r.limit_switches, r.hard_stops})
      if (!std::isnan(pair[0]) && !std::isnan(pair[1]) && !(pair[0] < pair[1]))
        bad(fmt::format("rails[{}]: the lower end of a pair must be below the upper ({} .. {})", i, pair[0], pair[1]));
  }
  if (c.machine_home_offset)
    for (const double h : *c.machine_home_offset)
      if (!std::isfinite(h)) bad("the machine's home offsets must be finite");
  if (c.tracker) validate(*c.tracker);
}

}  // namespace lindelta::sim
