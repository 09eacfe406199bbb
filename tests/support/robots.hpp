// Robots for tests and benchmarks beyond the reference one.
#pragma once
#include "lindelta/model/robot.hpp"

namespace lindelta::test {

// A calibrated, non-symmetric machine: the reference robot with every
// per-chain value changed by a different amount on each chain (f0, s, b, l,
// m_s, m_l, travel, pulley radius r, J_m), a heavier platform and a payload.
// The radii differ by up to 20 % between chains, so M = R M_d is far from
// symmetric here while M_d must stay so. No friction: the Pinocchio oracle
// models none.
Robot perturbed_robot();

}  // namespace lindelta::test
