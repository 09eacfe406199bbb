// The keys of where the sliders are: axes[].encoder, the homing: section,
// bus.nmt_reset, and the simulated machine's sim.start_position and
// sim.rails (docs/homing.md). Defaults that need the geometry (the method
// and offset that look for a home switch near the top of each rail) are
// filled once the URDF is read (finish_homing).
#pragma once
#include <array>

#include "lindelta/config/controller_config.hpp"
#include "lindelta/model/robot.hpp"
#include "yaml_reader.hpp"

namespace lindelta::config_detail {

struct HomingKeys {
  bool method = false, offset = false;  // given in the file
  std::array<int, 3> methods{};
  Vec3 offsets = Vec3::Zero();
  bool jump_speed = false;
};

void read_encoder(const Map& axis, canopen::AxisConfig& out);
void read_homing(const Map& top, ControllerConfig& cfg, HomingKeys& keys);
void read_nmt_reset(const Map& bus, canopen::BusConfig& out);
// `sim` is the sim: mapping.
void read_sim_start_and_rails(const Map& sim, sim::PlantConfig& out);
// Per axis: the method and offset given, else a home switch 20 mm below the
// top of its travel; the jump speed given, else 4 × limits.velocity.
void finish_homing(const Robot& robot, const HomingKeys& keys, ControllerConfig& cfg);

}  // namespace lindelta::config_detail
