// The immutable robot description (docs/model.md §2).
#pragma once
#include <array>
#include <string>

#include "lindelta/model/types.hpp"

namespace lindelta {

// One kinematic chain: rail, slider, parallelogram link.
struct Chain {
  Vec3 f0 = Vec3::Zero();  // slider joint centre at d = 0
  Vec3 s = Vec3::Zero();   // unit rail direction (+d moves the slider along it)
  Vec3 b = Vec3::Zero();   // platform joint offset from P
  double l = 0;            // link length, joint centre to joint centre
  double m_s = 0;          // slider (carriage + U joint) mass
  double m_l = 0;          // link mass (both rods of the parallelogram)
  double d_min = 0, d_max = 0;  // rail travel
};

// The drive of one axis, in motor units: θ = d / r.
struct Drive {
  double r = 0;    // pulley pitch radius
  double J_m = 0;  // rotor + coupling + pulley inertia about the motor axis
  // Friction in torque units: τ_f = F_c·tanh(θ̇/w_c) + F_v·θ̇ (off when zero).
  double F_c = 0, F_v = 0, w_c = 0.05;
};

// Below these margins the robot is treated as singular.
struct SingularityLimits {
  double min_transmission = 0.2;  // min_i e_i·s_i (dead point as → 0)
  double min_det_Jx = 0.05;       // |det J_x| (links coplanar as → 0)
};

struct Robot {
  std::string name;
  std::array<Chain, 3> chain;
  std::array<Drive, 3> drive;
  double m_p = 0;     // platform
  double m_load = 0;  // payload at P
  Vec3 g{0, 0, -9.80665};
  SingularityLimits singular;
};

// The paper's symmetric robot (docs/model.md §2.2): rails at 0, 120, 240 degrees.
struct SymmetricParams {
  double a = 0;      // static radius (rail axis meets the static-platform plane)
  double b = 0;      // platform joint radius
  double alpha = 0;  // rail inclination to horizontal [rad]
  double l = 0;      // link length
  double h = 0;      // slider height (U-joint offset from the rail axis)
  double r = 0;      // pulley pitch radius
  double m_p = 0, m_s = 0, m_l = 0, J_m = 0;
  double d_min = 0, d_max = 0;
};

Robot make_symmetric(const SymmetricParams& p, std::string name = "symmetric");

// The reference robot lindelta-ref (docs/model.md §2.3).
SymmetricParams reference_params();
Robot reference_robot();

}  // namespace lindelta
