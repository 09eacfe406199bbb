#include "lindelta/sim/plant_config.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace lindelta::sim {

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
  if (c.machine_home_offset)
    for (const double h : *c.machine_home_offset)
      if (!std::isfinite(h)) bad("the machine's home offsets must be finite");
  if (c.tracker) validate(*c.tracker);
}

}  // namespace lindelta::sim
