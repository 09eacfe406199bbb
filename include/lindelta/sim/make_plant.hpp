// The plant the config's sim.engine names. The lindelta engine is always
// there; another engine lives in its own library, which registers itself
// (lindelta_sim_pinocchio: use_pinocchio_engine()), so that lindelta::sim and
// what links it never depend on that engine's third-party code.
#pragma once
#include <array>
#include <memory>
#include <string>

#include "lindelta/canopen/master_config.hpp"
#include "lindelta/model/robot.hpp"
#include "lindelta/sim/plant.hpp"
#include "lindelta/sim/plant_config.hpp"

namespace lindelta::sim {

// `urdf`: the machine's URDF file (PlantConfig::machine_urdf, else the model's).
using PlantMaker = std::unique_ptr<Plant> (*)(const Robot& model, const PlantConfig& sim,
                                              const std::array<canopen::AxisConfig, 3>& axes, const std::string& urdf);

void register_engine(Engine engine, PlantMaker maker) noexcept;
bool engine_available(Engine engine) noexcept;

// Throws std::runtime_error naming the engine if this program was built
// without it, std::invalid_argument if the engine cannot build the machine.
std::unique_ptr<Plant> make_plant(const Robot& model, const PlantConfig& sim,
                                  const std::array<canopen::AxisConfig, 3>& axes, const std::string& model_urdf);

}  // namespace lindelta::sim
