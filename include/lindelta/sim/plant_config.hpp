// The simulation (the config's sim: section): how the simulated robot's
// "measured" behaviour differs from the model's, and how its drives behave.
#pragma once
#include <array>
#include <optional>
#include <string>

#include "lindelta/model/robot.hpp"
#include "lindelta/sim/drive_profile.hpp"
#include "lindelta/sim/tracker.hpp"

namespace lindelta::sim {

struct PlantConfig {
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
  // The machine's own encoder zeros (its setup's axes[i].home_offset): where
  // the drives' count 0 really is on each rail. Absent: the model's.
  std::optional<std::array<double, 3>> machine_home_offset;
  // A simulated measuring device watching the platform (sim.tracker), for
  // calibration campaigns on the simulated machine.
  std::optional<TrackerConfig> tracker;
  // The simulated drives, axis by axis (sim.drive): lenient until the master
  // copes with the strict profile.
  std::array<DriveProfile, 3> drives = {DriveProfile::lenient(), DriveProfile::lenient(), DriveProfile::lenient()};
};

// Throws std::invalid_argument naming the field.
void validate(const PlantConfig& config);

}  // namespace lindelta::sim
