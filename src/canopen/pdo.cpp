#include "lindelta/canopen/pdo.hpp"

#include "lindelta/canopen/objects.hpp"

namespace lindelta::canopen {

PdoMapping default_rpdo(DriveMode mode) noexcept {
  PdoMapping m;
  if (mode == DriveMode::Csp) {
    m.entry[0] = {od::controlword, 0, 16};
    m.entry[1] = {od::target_position, 0, 32};
    m.entry[2] = {od::torque_offset, 0, 16};
    m.count = 3;
  } else {
    m.entry[0] = {od::controlword, 0, 16};
    m.entry[1] = {od::target_torque, 0, 16};
    m.count = 2;
  }
  return m;
}

PdoMapping default_tpdo() noexcept {
  PdoMapping m;
  m.entry[0] = {od::statusword, 0, 16};
  m.entry[1] = {od::position_actual, 0, 32};
  m.entry[2] = {od::torque_actual, 0, 16};
  m.count = 3;
  return m;
}

PdoMapping velocity_tpdo() noexcept {
  PdoMapping m;
  m.entry[0] = {od::velocity_actual, 0, 32};
  m.count = 1;
  return m;
}

}  // namespace lindelta::canopen
