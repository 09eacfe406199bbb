#include "lindelta/calibrate/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "lindelta/model/data.hpp"
#include "lindelta/model/kinematics.hpp"

namespace lindelta::calibrate {

Geometry geometry_of(const Setup& setup) {
  Geometry g;
  for (std::size_t i = 0; i < 3; ++i) {
    const Chain& ch = setup.robot.chain[i];
    g.f0[i] = ch.f0;
    g.s[i] = ch.s;
    g.b[i] = ch.b;
    g.l[static_cast<int>(i)] = ch.l;
    g.home[static_cast<int>(i)] = setup.config.axis[i].home_offset;
  }
  return g;
}

Robot with_geometry(Robot robot, const Geometry& g) {
  for (std::size_t i = 0; i < 3; ++i) {
    Chain& ch = robot.chain[i];
    ch.f0 = g.f0[i];
    ch.s = g.s[i];
    ch.b = g.b[i];
    ch.l = g.l[static_cast<int>(i)];
  }
  return robot;
}

Vec3 centre(const Geometry& g, int i) {
  const auto k = static_cast<std::size_t>(i);
  return g.f0[k] + g.home[i] * g.s[k] - g.b[k];
}

double inclination(const Vec3& s) { return std::asin(std::clamp(-s.z() / s.norm(), -1.0, 1.0)); }
double azimuth(const Vec3& s) { return std::atan2(-s.y(), -s.x()); }

Geometry as_built(const Geometry& nominal, const BuildErrors& e, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Geometry g = nominal;
  for (std::size_t i = 0; i < 3; ++i) {
    const int k = static_cast<int>(i);
    for (int a = 0; a < 3; ++a) g.f0[i][a] += e.position * u(rng);
    for (int a = 0; a < 3; ++a) g.b[i][a] += e.position * u(rng);
    g.home[k] += e.position * u(rng);
    // Two axes across the rail: horizontal, and the one completing it.
    Vec3 h = Vec3::UnitZ().cross(g.s[i]);
    if (h.norm() < 1e-6) h = Vec3::UnitX().cross(g.s[i]);
    h.normalize();
    const Vec3 v = g.s[i].cross(h).normalized();
    const double ta = e.angle * u(rng), tb = e.angle * u(rng);
    g.s[i] = (Eigen::AngleAxisd(ta, h) * Eigen::AngleAxisd(tb, v) * g.s[i]).normalized();
    g.l[k] += e.length * u(rng);
  }
  return g;
}

bool platform(const Robot& robot, const Geometry& g, const Vec3& rho, Vec3& P) {
  const Robot r = with_geometry(robot, g);
  Data data;
  const Status st = forward_kinematics(r, data, rho + g.home);
  if (st != Status::Ok && st != Status::OutOfTravel) return false;
  P = data.P;
  return true;
}

}  // namespace lindelta::calibrate
