#include "lindelta/canopen/master_config.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <stdexcept>

#include "lindelta/canopen/units.hpp"

namespace lindelta::canopen {

void validate(const MasterConfig& c) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("CANopen master: " + what); };
  if (!(c.cycle_rate > 0 && std::isfinite(c.cycle_rate))) bad(fmt::format("cycle_rate {} Hz must be > 0", c.cycle_rate));
  if (c.axes.empty() || c.axes.size() > 127) bad(fmt::format("{} axes (need 1..127)", c.axes.size()));
  const BusConfig& b = c.bus;
  if (!(b.sdo_timeout > 0 && std::isfinite(b.sdo_timeout))) bad(fmt::format("bus.sdo_timeout {} s must be > 0", b.sdo_timeout));
  if (!(b.boot_timeout > 0 && std::isfinite(b.boot_timeout))) bad(fmt::format("bus.boot_timeout {} s must be > 0", b.boot_timeout));
  if (!(b.heartbeat_period >= 0 && b.heartbeat_period <= 65.535))
    bad(fmt::format("bus.heartbeat_period {} s must be in [0, 65.535]", b.heartbeat_period));
  if (b.heartbeat_period > 0 && !(b.heartbeat_timeout > b.heartbeat_period && b.heartbeat_timeout <= 65.535))
    bad(fmt::format("bus.heartbeat_timeout {} s must exceed the heartbeat period {} s (and be at most 65.535 s)",
                    b.heartbeat_timeout, b.heartbeat_period));
  if (!(b.bitrate > 0)) bad(fmt::format("bus.bitrate {} must be > 0", b.bitrate));
  if (b.pdo_timeout_cycles < 1) bad(fmt::format("bus.pdo_timeout_cycles {} must be >= 1", b.pdo_timeout_cycles));
  if (c.master_node < 1 || c.master_node > 127) bad(fmt::format("master_node {} must be 1..127", c.master_node));
  if (!(c.fault_reset_timeout > 0 && std::isfinite(c.fault_reset_timeout)))
    bad(fmt::format("fault_reset_timeout {} s must be > 0", c.fault_reset_timeout));
  if (!(c.mode_timeout > 0 && std::isfinite(c.mode_timeout))) bad(fmt::format("mode_timeout {} s must be > 0", c.mode_timeout));
  const QuickStopConfig& q = c.quick_stop;
  if (q.option_code && *q.option_code > 8)
    bad(fmt::format("quick_stop.option_code {} must be 0..8 (CiA 402) or negative (manufacturer specific)", *q.option_code));
  if (!(q.deceleration >= 0 && std::isfinite(q.deceleration)))
    bad(fmt::format("quick_stop.deceleration {} m/s² must be >= 0", q.deceleration));
  const HomingConfig& h = c.homing;
  if (!(h.search_speed > 0 && std::isfinite(h.search_speed)) || !(h.zero_speed > 0 && std::isfinite(h.zero_speed)))
    bad(fmt::format("homing speeds {} and {} m/s must be > 0", h.search_speed, h.zero_speed));
  if (!(h.acceleration > 0 && std::isfinite(h.acceleration)))
    bad(fmt::format("homing.acceleration {} m/s² must be > 0", h.acceleration));
  if (!(h.timeout > 0 && std::isfinite(h.timeout))) bad(fmt::format("homing.timeout {} s must be > 0", h.timeout));
  if (!(h.jump_speed >= 0 && std::isfinite(h.jump_speed))) bad(fmt::format("homing.jump_speed {} m/s must be >= 0", h.jump_speed));
  std::array<bool, 128> used{};
  for (std::size_t i = 0; i < c.axes.size(); ++i) {
    const AxisConfig& a = c.axes[i];
    const std::string where = fmt::format("axis {} (node {}): ", i, a.node_id);
    if (a.node_id < 1 || a.node_id > 127) bad(where + "node id must be 1..127");
    if (used[a.node_id]) bad(where + "node id used twice");
    used[a.node_id] = true;
    if (c.produce_heartbeat && a.node_id == c.master_node)
      bad(where + fmt::format("node id is the master's own (master_node {})", c.master_node));
    if (!(a.counts_per_rev > 0 && std::isfinite(a.counts_per_rev))) bad(where + "counts_per_rev must be > 0");
    if (!(a.pulley_radius > 0 && std::isfinite(a.pulley_radius))) bad(where + "pulley radius must be > 0");
    if (a.polarity != 1 && a.polarity != -1) bad(where + "polarity must be +1 or -1");
    if (!(a.rated_torque >= 0 && std::isfinite(a.rated_torque)) || !(a.max_torque >= 0 && std::isfinite(a.max_torque)))
      bad(where + "rated and max torque must be finite and >= 0");
    if (!std::isfinite(a.home_offset)) bad(where + "home offset must be finite");
    if (q.deceleration > 0 && a.counts_per_rev > 0 && a.pulley_radius > 0 &&
        !(q.deceleration * AxisScaling{a.counts_per_rev, a.pulley_radius}.counts_per_metre() < 4294967295.0))
      bad(where + fmt::format("quick_stop.deceleration {} m/s² does not fit 0x6085 (UNSIGNED32 counts/s²)", q.deceleration));
    if (!known_homing_method(a.homing_method))
      bad(where + fmt::format("homing method {} is none lindelta knows (17-22, 33, 34, 35, 37, -1, -2)", a.homing_method));
    if (!std::isfinite(a.homing_offset)) bad(where + "homing offset must be finite");
    if (a.counts_per_rev > 0 && a.pulley_radius > 0) {
      const double cpm = AxisScaling{a.counts_per_rev, a.pulley_radius}.counts_per_metre();
      if (!(std::abs(a.homing_offset) * cpm < 2147483647.0))
        bad(where + fmt::format("homing offset {} m does not fit 0x607C (INTEGER32 counts)", a.homing_offset));
      if (!(std::max(h.search_speed, h.zero_speed) * cpm < 4294967295.0) || !(h.acceleration * cpm < 4294967295.0))
        bad(where + "homing speeds or acceleration do not fit 0x6099 / 0x609A (UNSIGNED32 counts/s, counts/s²)");
    }
    const double hb = a.heartbeat_timeout > 0 ? a.heartbeat_timeout : b.heartbeat_timeout;
    if (b.heartbeat_period > 0 && !(hb > b.heartbeat_period))
      bad(where + fmt::format("heartbeat timeout {} s must exceed the heartbeat period {} s", hb, b.heartbeat_period));
  }
}

}  // namespace lindelta::canopen
