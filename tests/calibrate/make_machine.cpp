// Writes a simulated machine as built: the model's setup with the geometry of
// calibrate::as_built(its geometry, the default errors, SEED) — every joint
// centre and encoder zero up to ±1 mm off, every rail direction up to ±0.5°
// about two axes, every link up to ±0.5 mm. config/calib/machine.yaml is
//   calibrate_make_machine config/lindelta.yaml 23 config/calib/machine.yaml
// (tests/calibrate/test_demo_machine.cpp checks that it still is).
#include <fmt/format.h>

#include <cstdlib>
#include <string>

#include "lindelta/calibrate/geometry.hpp"
#include "lindelta/calibrate/write_calibration.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    fmt::print(stderr, "usage: calibrate_make_machine MODEL.yaml SEED OUT.yaml\n");
    return 2;
  }
  using namespace lindelta;
  const Setup model = load_setup(argv[1]);
  const unsigned seed = static_cast<unsigned>(std::stoul(argv[2]));
  const calibrate::Geometry g = calibrate::as_built(calibrate::geometry_of(model), {}, seed);
  const calibrate::WrittenCalibration w = calibrate::write_calibration(
      argv[1], g, argv[3],
      fmt::format("A simulated machine as built (docs/calibration.md): {} with every joint\n"
                  "centre (f0_i, b_i) and encoder zero (home_offset) up to ±1 mm off, every rail direction\n"
                  "up to ±0.5° about two axes across it, every link up to ±0.5 mm: calibrate::as_built,\n"
                  "seed {}, written by calibrate_make_machine {} {} {}.\n"
                  "A model names it as sim.plant; the controller never sees it.",
                  argv[1], seed, argv[1], seed, argv[3]));
  for (const std::string& c : w.changes) fmt::print("{}\n", c);
  return 0;
}
