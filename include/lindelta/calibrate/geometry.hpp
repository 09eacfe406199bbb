// The machine's geometry as calibration sees it (docs/calibration.md): per
// chain the slider joint centre f0_i at d = 0, the unit rail direction s_i,
// the platform joint offset b_i, the link length l_i, and each axis' encoder
// zero home_i (the config's home_offset: slider position d at count 0), all
// in the robot's base frame. The platform centre for an encoder reading
// ρ_i = d_i − home_i (metres from count 0) solves |P + b_i − f0_i − (ρ_i + home_i) s_i| = l_i.
#pragma once
#include <array>

#include "lindelta/config/load.hpp"
#include "lindelta/model/robot.hpp"

namespace lindelta::calibrate {

struct Geometry {
  std::array<Vec3, 3> f0{}, s{}, b{};
  Vec3 l = Vec3::Zero();
  Vec3 home = Vec3::Zero();
};

Geometry geometry_of(const Setup& setup);
// `robot` with the chains' f0, s, b, l of `g` (masses, travel, drives kept).
Robot with_geometry(Robot robot, const Geometry& g);

// What the measurements see of chain i: the centre of its sphere at encoder
// count 0, f0_i + home_i s_i − b_i (the three raw quantities only in this sum).
Vec3 centre(const Geometry& g, int i);

// Rail direction as angles, with the symmetric robot's convention
// s = (−cos α cos φ, −cos α sin φ, −sin α) (docs/model.md §2.2): the
// inclination α below the horizontal and the azimuth φ of the rail's foot.
double inclination(const Vec3& s);
double azimuth(const Vec3& s);

// A machine as built, for simulation: `nominal` with each coordinate of every
// joint centre (f0_i, b_i) and every encoder zero off by up to `position`,
// every rail direction turned by up to `angle` about each of two axes across
// it, and every link length off by up to `length`, uniformly at random.
struct BuildErrors {
  double position = 1e-3;               // [m]
  double angle = 0.5 * 3.14159265358979323846 / 180;  // [rad]
  double length = 0.5e-3;               // [m]
};
Geometry as_built(const Geometry& nominal, const BuildErrors& errors, unsigned seed);

// Platform centre for encoder readings ρ (d − home) by the model's FK; false
// if the three spheres do not meet in the robot's assembly mode.
bool platform(const Robot& robot, const Geometry& g, const Vec3& rho, Vec3& P);

}  // namespace lindelta::calibrate
