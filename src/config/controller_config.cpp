#include "lindelta/config/controller_config.hpp"

namespace lindelta {

canopen::MasterConfig master_config(const ControllerConfig& c) {
  canopen::MasterConfig m;
  m.mode = c.mode;
  m.cycle_rate = c.cycle_rate;
  m.bus = c.bus;
  m.axes.assign(c.axis.begin(), c.axis.end());
  return m;
}

}  // namespace lindelta
