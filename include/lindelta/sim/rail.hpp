// The simulated rails with every default filled in (sim.rails: the home
// switch where the configured homing looks, the limit switches 3 mm inside
// the travel, the hard stops 5 mm beyond it, the index pulse at the home
// position), and the same rail as one drive's homing inputs see it, in its
// motor angle θ = polarity·(d − home_offset)/r.
#pragma once
#include <array>
#include <vector>

#include "lindelta/canopen/master_config.hpp"
#include "lindelta/model/robot.hpp"
#include "lindelta/sim/drive.hpp"
#include "lindelta/sim/plant_config.hpp"

namespace lindelta::sim {

struct Rail {
  double home_switch = 0;               // [m] edge; on between it and the top
  double limit_low = 0, limit_high = 0;  // [m] on below / above
  double hard_low = 0, hard_high = 0;    // [m] mechanical ends
  double index = 0;                     // [m] an index pulse position
  double bounce = 0;                    // [m]
  bool top_low = true;                  // the top of the rail is its low end (d_min)
};

// `machine`: the simulated robot before plant_robot() widens its travel.
std::array<Rail, 3> resolve_rails(const Robot& machine, const PlantConfig& sim,
                                  const std::array<canopen::AxisConfig, 3>& axes);
RailSensors rail_sensors(const Rail& rail, const canopen::AxisConfig& axis);

// Each drive's encoder kind (axes[i].encoder) and homing inputs (sim.rails[i]);
// `plant_stops`: a plant has the hard stops, else the drive's built-in motor.
void fit_rails(std::vector<DriveParams>& params, const Robot& machine, const PlantConfig& sim,
               const std::array<canopen::AxisConfig, 3>& axes, bool plant_stops);

// The simulated machine's slider positions at power-up (PlantConfig's
// start_position, a random pose, else IK of `start_pose`); throws
// std::invalid_argument naming the pose if the machine cannot stand there.
Vec3 start_positions(const Robot& machine, const PlantConfig& sim, const Vec3& start_pose);

}  // namespace lindelta::sim
