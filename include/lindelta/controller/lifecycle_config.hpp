// How the controller walks through its lifecycle: the timeout of every
// transition, what counts as standstill, and the power state a stop ends in
// (config/lindelta.yaml, section `lifecycle`; every key optional). Plain data;
// the loader checks the ranges with file and line.
#pragma once
#include <array>

namespace lindelta::controller {

// The CiA 402 state every drive is left in once it stands still.
enum class FinalState : unsigned char {
  DisableVoltage,  // Switch on disabled (controlword 0x00): power stage off, brake on
  Shutdown,        // Ready to switch on (0x06): power stage off, brake on, one step from enabling
};

struct LifecycleConfig {
  double feedback_timeout = 0.5;   // [s] first TPDO from every drive once the bus is operational
  double settle_time = 0.01;       // [s] of fresh TPDOs before the positions are taken as the start
  double enable_timeout = 2.0;     // [s] every drive in Operation enabled
  double start_hold = 0.1;         // [s] holding the start pose, enabled, before the motion begins
  double standstill_velocity = 0.002;  // [m/s] |slider speed estimate| below which a drive may be at rest ...
  int standstill_cycles = 20;      // ... for this many consecutive cycles, with a TPDO in each
  double standstill_timeout = 1.0; // [s] from the stop command to confirmed standstill; then a fault (see lifecycle.hpp)
  double disable_timeout = 0.5;    // [s] from standstill to the final state
  FinalState final_state = FinalState::DisableVoltage;
  // Homing: all drives started in the same cycle (a delta's sliders move
  // together, the platform parallel to the rails' common axis), or one after
  // the other in home_order (axis indices 0..2).
  bool home_together = true;
  std::array<int, 3> home_order{0, 1, 2};
};

}  // namespace lindelta::controller
