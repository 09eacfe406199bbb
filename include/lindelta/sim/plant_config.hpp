// The simulation (the config's sim: section): how the simulated robot's
// "measured" behaviour differs from the model's, and how its drives behave.
#pragma once
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "lindelta/model/robot.hpp"
#include "lindelta/sim/drive_profile.hpp"
#include "lindelta/sim/tracker.hpp"

namespace lindelta::sim {

// Who integrates the simulated robot (sim.engine; sim/plant.hpp).
enum class Engine { Lindelta, Pinocchio };
std::string_view to_string(Engine e) noexcept;

// One simulated rail (sim.rails), in slider positions d [m]; a NaN is the
// default named. The top of a rail is its end with the higher z.
struct RailConfig {
  static constexpr double unset = std::numeric_limits<double>::quiet_NaN();
  double home_switch = unset;  // the home switch's edge; on from it to the top (default: the configured home position)
  std::array<double, 2> limit_switches{unset, unset};  // on below the first, above the second (default: 3 mm inside the travel)
  std::array<double, 2> hard_stops{unset, unset};      // the rail's mechanical ends (default: 5 mm beyond the travel)
  double index = unset;        // a position of the index pulse, one per motor revolution (default: the home position)
  double bounce = 0;           // the switches chatter within this of their edges
};

struct PlantConfig {
  Engine engine = Engine::Lindelta;
  double mass_mismatch = 0.0;    // relative error of the plant's masses vs the model (0.05 = +5 %), > -1
  bool friction = false;         // plant uses the friction below even when the model has none
  double friction_coulomb = 0.0; // [N·m] plant friction when `friction` is on
  double friction_viscous = 0.0; // [N·m·s/rad]
  double torque_noise = 0.0;     // [N·m] standard deviation of the torque sensor
  int substeps = 10;             // plant integration steps per control cycle
  unsigned seed = 1;
  // Another machine than the controller's model (the config's sim.plant: a
  // setup of its own, YAML + URDF): the robot the simulated drives move, with
  // the keys above applied on top. Absent: the plant is the model. Its payload
  // is its own setup's unless the trajectory names one (then both carry that).
  std::optional<Robot> machine;
  std::string machine_setup;  // the YAML it came from, for messages
  std::string machine_urdf;   // the plant's URDF: the machine's, else the model's (the pinocchio engine builds its tree from it)
  // The machine's own encoder zeros (its setup's axes[i].home_offset): where
  // the drives' count 0 really is on each rail. Absent: the model's.
  std::optional<std::array<double, 3>> machine_home_offset;
  // A simulated measuring device watching the platform (sim.tracker), for
  // calibration campaigns on the simulated machine.
  std::optional<TrackerConfig> tracker;
  // The simulated drives, axis by axis (sim.drive): lenient until the master
  // copes with the strict profile.
  std::array<DriveProfile, 3> drives = {DriveProfile::lenient(), DriveProfile::lenient(), DriveProfile::lenient()};
  // Where the sliders truly stand at power-up (sim.start_position): these d, a
  // random pose (seeded by `seed`, inside the travel), or (neither) the start pose given.
  std::optional<Vec3> start_position;
  bool random_start = false;
  std::array<RailConfig, 3> rails{};
};

// Throws std::invalid_argument naming the field.
void validate(const PlantConfig& config);

}  // namespace lindelta::sim
