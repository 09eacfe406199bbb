#include "lindelta/model/robot.hpp"

#include <cmath>
#include <numbers>

namespace lindelta {

Robot make_symmetric(const SymmetricParams& p, std::string name) {
  Robot robot;
  robot.name = std::move(name);
  robot.m_p = p.m_p;
  const double ca = std::cos(p.alpha), sa = std::sin(p.alpha);
  for (int i = 0; i < 3; ++i) {
    const double phi = i * 2.0 * std::numbers::pi / 3.0;
    const Vec3 c(std::cos(phi), std::sin(phi), 0.0);
    const Vec3 s(-ca * c.x(), -ca * c.y(), -sa);   // down and inward
    const Vec3 n(-sa * c.x(), -sa * c.y(), ca);    // rail normal toward the machine axis
    Chain& ch = robot.chain[i];
    ch.f0 = p.a * c + p.h * n;
    ch.s = s;
    ch.b = p.b * c;
    ch.l = p.l;
    ch.m_s = p.m_s;
    ch.m_l = p.m_l;
    ch.d_min = p.d_min;
    ch.d_max = p.d_max;
    robot.drive[i].r = p.r;
    robot.drive[i].J_m = p.J_m;
  }
  return robot;
}

SymmetricParams reference_params() {
  SymmetricParams p;
  p.a = 0.650;
  p.b = 0.063;
  p.alpha = 52.0 * std::numbers::pi / 180.0;
  p.l = 0.600;
  p.h = 0.065;
  p.r = 0.031;
  p.m_p = 0.35;
  p.m_s = 0.80;
  p.m_l = 0.12;
  p.J_m = 0.42e-4 + 0.05e-4 + 1.20e-4;  // rotor + coupling + pulley
  p.d_min = 0.30;
  p.d_max = 0.90;
  return p;
}

Robot reference_robot() { return make_symmetric(reference_params(), "lindelta-ref"); }

}  // namespace lindelta
