// The simulated drive's object dictionary: which objects it has (with a
// typical drive's factory PDO mapping), the rules a write must pass beyond
// the generic ones, and what a write sets off.
#include <algorithm>
#include <cmath>

#include "drive_impl.hpp"
#include "lindelta/canopen/pdo.hpp"
#include "lindelta/canopen/sdo_abort.hpp"
#include "lindelta/canopen/units.hpp"

namespace lindelta::sim {

using namespace lindelta::canopen;
using detail::Access;
using detail::Entry;
namespace ac = canopen::abort_code;

void SimDrive::Impl::build_objects() {
  constexpr Access Ro = Access::Ro, Rw = Access::Rw, Const = Access::Const;
  const std::uint8_t n = prm.node;
  od.add(od::device_type, 0, 4, Const, 0x00020000u | device_profile_402);
  od.add(od::error_register, 0, 1, Ro, 0);
  od.add(od::cycle_period, 0, 4, Rw, 0);
  od.add_string(od::device_name, 0, Const, "lindelta simulated CiA 402 drive");
  od.add(od::consumer_heartbeat, 0, 1, Const, 1);
  od.add(od::consumer_heartbeat, 1, 4, Rw, 0);  // node << 16 | time [ms]
  od.add(od::producer_heartbeat, 0, 2, Rw, 0);
  od.add(od::identity, 0, 1, Const, 4);
  od.add(od::identity, 1, 4, Const, 0x004C4454);  // vendor id ("LDT")
  od.add(od::identity, 2, 4, Const, 0x402);
  od.add(od::identity, 3, 4, Const, 1);
  od.add(od::identity, 4, 4, Const, n);
  // PDO defaults like a typical drive: RPDO1 controlword, RPDO2 controlword + mode,
  // TPDO1 statusword, TPDO2 statusword + mode display; PDO 3 and 4 invalid and empty.
  for (std::uint16_t k = 0; k < 4; ++k) {
    const std::uint32_t valid = k < 2 ? 0 : cob::invalid;
    const auto rc = static_cast<std::uint16_t>(od::rpdo_comm + k), tc = static_cast<std::uint16_t>(od::tpdo_comm + k);
    od.add(rc, 0, 1, Const, 2);
    od.add(rc, 1, 4, Rw, valid | (cob::rpdo1 + 0x100u * k + n));
    od.add(rc, 2, 1, Rw, 255);
    od.add(tc, 0, 1, Const, 5);
    od.add(tc, 1, 4, Rw, valid | (cob::tpdo1 + 0x100u * k + n));
    od.add(tc, 2, 1, Rw, 255);
    od.add(tc, 3, 2, Rw, 0);
    od.add(tc, 5, 2, Rw, 0);
    PdoMapping rm, tm;
    if (k == 0) {
      rm.entry[0] = {od::controlword, 0, 16};
      rm.count = 1;
      tm.entry[0] = {od::statusword, 0, 16};
      tm.count = 1;
      if (prm.fixed_mapping == mode_csp || prm.fixed_mapping == mode_cst) {
        rm = default_rpdo(prm.fixed_mapping == mode_csp ? DriveMode::Csp : DriveMode::Cst);
        tm = default_tpdo();
      }
    }
    if (k == 1) {
      rm.entry[0] = {od::controlword, 0, 16};
      rm.entry[1] = {od::modes_of_operation, 0, 8};
      rm.count = 2;
      tm.entry[0] = {od::statusword, 0, 16};
      tm.entry[1] = {od::modes_display, 0, 8};
      tm.count = 2;
    }
    for (int rx = 0; rx < 2; ++rx) {
      const PdoMapping& m = rx ? rm : tm;
      const auto idx = static_cast<std::uint16_t>((rx ? od::rpdo_map : od::tpdo_map) + k);
      od.add(idx, 0, 1, Rw, m.count);
      for (std::uint8_t s = 1; s <= 8; ++s) od.add(idx, s, 4, Rw, s <= m.count ? m.entry[s - 1].encoded() : 0);
    }
  }
  od.add_domain(0x2000, 0);  // "user data", for segmented transfers
  od.add(od::error_code, 0, 2, Ro, 0, true);
  od.add(od::controlword, 0, 2, Rw, 0, true);
  od.add(od::statusword, 0, 2, Ro, 0, true);
  const auto to_counts = [&](double rad) {
    return static_cast<std::uint32_t>(std::clamp(std::lround(rad / motion.rad_per_count()), 1L, 0xFFFFFFFFL));
  };
  od.add(od::quick_stop_option, 0, 2, Rw, static_cast<std::uint16_t>(prm.quick_stop_option));
  od.add(od::halt_option, 0, 2, Rw, static_cast<std::uint16_t>(prm.halt_option));
  od.add(od::fault_reaction_option, 0, 2, Rw, static_cast<std::uint16_t>(prm.fault_reaction_option));
  od.add(od::profile_deceleration, 0, 4, Rw, to_counts(prm.profile_deceleration), true);
  od.add(od::quick_stop_deceleration, 0, 4, Rw, to_counts(prm.quick_stop_deceleration), true);
  od.add(od::modes_of_operation, 0, 1, Rw, 0, true);
  od.add(od::modes_display, 0, 1, Ro, 0, true);
  od.add(od::position_actual, 0, 4, Ro, 0, true);
  od.add(od::following_error_window, 0, 4, Rw, prm.following_error_window);
  od.add(od::velocity_actual, 0, 4, Ro, 0, true);
  od.add(od::target_torque, 0, 2, Rw, 0, true);
  od.add(od::max_torque, 0, 2, Rw, static_cast<std::uint32_t>(std::lround(prm.max_torque / prm.rated_torque * 1000)), true);
  od.add(od::rated_torque, 0, 4, Const, static_cast<std::uint32_t>(std::lround(prm.rated_torque * 1000)));
  od.add(od::torque_actual, 0, 2, Ro, 0, true);
  od.add(od::target_position, 0, 4, Rw, 0, true);
  od.add(od::torque_offset, 0, 2, Rw, 0, true);
  od.add(od::interpolation_period, 0, 1, Const, 2);
  od.add(od::interpolation_period, 1, 1, Rw, 1);
  od.add(od::interpolation_period, 2, 1, Rw, static_cast<std::uint8_t>(-3));
  od.add(od::supported_modes, 0, 4, Ro, prm.supported_modes);
  od.freeze();
  auto at = [this](std::uint16_t i, std::uint8_t s) { return od.find(i, s); };
  o = {at(od::controlword, 0),         at(od::statusword, 0),       at(od::modes_of_operation, 0),
       at(od::modes_display, 0),       at(od::position_actual, 0),  at(od::velocity_actual, 0),
       at(od::torque_actual, 0),       at(od::target_position, 0),  at(od::target_torque, 0),
       at(od::torque_offset, 0),       at(od::max_torque, 0),       at(od::error_code, 0),
       at(od::error_register, 0),      at(od::producer_heartbeat, 0), at(od::interpolation_period, 1),
       at(od::interpolation_period, 2), at(od::following_error_window, 0), at(od::quick_stop_option, 0),
       at(od::consumer_heartbeat, 1),  at(od::halt_option, 0),      at(od::fault_reaction_option, 0),
       at(od::profile_deceleration, 0), at(od::quick_stop_deceleration, 0)};
}

double SimDrive::Impl::period() const noexcept {
  const double t = o.ip_value->u32() * std::pow(10.0, static_cast<std::int8_t>(o.ip_index->u32()));
  return t > 0 ? t : 1e-3;
}

void SimDrive::Impl::refresh() noexcept {
  o.sw->set(statusword());
  o.pos->set(static_cast<std::uint32_t>(AxisScaling::saturate(motion.counts())));
  o.vel->set(static_cast<std::uint32_t>(AxisScaling::saturate(motion.velocity() / motion.rad_per_count())));
  const double pm = std::round(motion.measured_torque() / prm.rated_torque * 1000.0);
  o.tq->set(static_cast<std::uint16_t>(static_cast<std::int16_t>(std::clamp(pm, -32768.0, 32767.0))));
}

std::uint32_t SimDrive::Impl::read_object(std::uint16_t index, std::uint8_t sub, const Entry*& out) noexcept {
  if (inj.abort_code && !inj.abort_writes_only && index == inj.abort_index && sub == inj.abort_sub)
    return inj.abort_code;
  refresh();
  const Entry* e = od.find(index, sub);
  if (!e) return od.missing(index);
  out = e;
  return 0;
}

std::uint32_t SimDrive::Impl::may_download(std::uint16_t index, std::uint8_t sub) noexcept {
  const Entry* e = od.find(index, sub);
  if (!e) return od.missing(index);
  return e->access == Access::Rw ? 0 : ac::read_only;
}

// CiA 402 value ranges of the objects whose codes the drive acts on.
static std::uint32_t check_range(std::uint16_t index, std::uint32_t v) noexcept {
  const auto code = static_cast<std::int16_t>(v);
  switch (index) {
    case od::quick_stop_option:
      return code < 0 ? ac::value_too_low : code > 8 ? ac::value_too_high : 0;
    case od::halt_option:
      return code < 1 ? ac::value_too_low : code > 4 ? ac::value_too_high : 0;
    case od::fault_reaction_option:
      return code < 0 ? ac::value_too_low : code > 4 ? ac::value_too_high : 0;
    case od::profile_deceleration:
    case od::quick_stop_deceleration:
      return v == 0 ? ac::value_too_low : 0;
    default:
      return 0;
  }
}

std::uint32_t SimDrive::Impl::write_object(std::uint16_t index, std::uint8_t sub, const std::uint8_t* data,
                                           std::size_t n) noexcept {
  if (inj.abort_code && index == inj.abort_index && sub == inj.abort_sub) return inj.abort_code;
  Entry* e = nullptr;
  if (const std::uint32_t r = od.check_write(index, sub, n, e)) return r;
  const std::uint32_t v = get_le(data, static_cast<int>(std::min<std::size_t>(n, 4)));
  if (detail::PdoEngine::is_pdo_object(index)) {
    bool stored = false;
    if (const std::uint32_t r = pdo.write(*e, v, inj.mapping_read_only, stored)) return r;
    if (stored) return 0;
  }
  if (index == od::modes_of_operation) {
    const auto m = static_cast<std::int8_t>(v);
    if (power.last_controlword() & cw::halt) return ac::device_state;
    if (!(prm.supported_modes & supported_mode_bit(m)) || (inj.refused_modes & supported_mode_bit(m))) return ac::bad_value;
    e->set(v);
    if (!inj.mode_stuck) o.mode_disp->set(v);
    return 0;
  }
  if (const std::uint32_t r = check_range(index, v)) return r;
  detail::ObjectDictionary::store(*e, data, n);
  if (index == od::controlword) controlword(static_cast<std::uint16_t>(v));
  if (index == od::producer_heartbeat) nmt.restart_heartbeat(now, v);
  return 0;
}

void SimDrive::Impl::rpdo_value(Entry& e, const std::uint8_t* data, int bytes) noexcept {
  if (&e == o.mode_op) {
    write_object(e.index, e.sub, data, static_cast<std::size_t>(bytes));  // the same rules as by SDO
    return;
  }
  const std::uint32_t v = get_le(data, bytes);
  e.set(v);
  if (&e == o.cw) controlword(static_cast<std::uint16_t>(v));
}

}  // namespace lindelta::sim
