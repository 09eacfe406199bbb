#include "lindelta/sim/make_plant.hpp"

#include <atomic>
#include <stdexcept>

#include "lindelta/sim/lindelta_plant.hpp"

namespace lindelta::sim {
namespace {
std::atomic<PlantMaker> pinocchio_maker{nullptr};
}

void register_engine(Engine engine, PlantMaker maker) noexcept {
  if (engine == Engine::Pinocchio) pinocchio_maker.store(maker);
}

bool engine_available(Engine engine) noexcept {
  return engine == Engine::Lindelta || pinocchio_maker.load() != nullptr;
}

std::unique_ptr<Plant> make_plant(const Robot& model, const PlantConfig& sim,
                                  const std::array<canopen::AxisConfig, 3>& axes, const std::string& model_urdf) {
  if (sim.engine == Engine::Lindelta) return std::make_unique<LindeltaPlant>(model, sim, axes);
  const PlantMaker maker = pinocchio_maker.load();
  if (!maker)
    throw std::runtime_error(
        "sim.engine: pinocchio: this program was built without the Pinocchio engine (tools/pinocchio/setup.sh "
        "BUILD_DIR, then configure with -DLINDELTA_PINOCCHIO_PREFIX=...; tools/build.sh does both)");
  return maker(model, sim, axes, sim.machine_urdf.empty() ? model_urdf : sim.machine_urdf);
}

}  // namespace lindelta::sim
