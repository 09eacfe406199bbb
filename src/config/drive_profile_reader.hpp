// sim.drive: how the simulated drives behave (sim::DriveProfile), a named
// profile with overrides for all three and per axis.
#pragma once
#include <array>

#include "lindelta/sim/drive_profile.hpp"
#include "yaml_reader.hpp"

namespace lindelta::config_detail {

// `sim` is the sim: mapping, with a drive: key.
void read_drive_profiles(const Map& sim, std::array<sim::DriveProfile, 3>& out);

}  // namespace lindelta::config_detail
