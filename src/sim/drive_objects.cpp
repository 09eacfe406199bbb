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

namespace {
constexpr Access Ro = Access::Ro, Rw = Access::Rw, Const = Access::Const;
}  // namespace

void SimDrive::Impl::build_objects() {
  add_communication_objects();
  add_pdo_objects();
  add_drive_objects();
  od.freeze();
  bind_objects();
}

// CiA 301's communication area (0x1000 ..), the PDOs' apart.
void SimDrive::Impl::add_communication_objects() {
  const std::uint8_t n = prm.node;
  od.add(od::device_type, 0, 4, Const, 0x00020000u | device_profile_402);
  od.add(od::error_register, 0, 1, Ro, 0);
  od.add(od::error_history, 0, 1, Rw, 0);  // writing 0 clears it
  for (std::uint8_t k = 1; k <= detail::ErrorState::kHistory; ++k) od.add(od::error_history, k, 4, Ro, 0);
  od.add(od::sync_cob_id, 0, 4, Rw, cob::sync);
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
  od.add(od::emcy_cob_id, 0, 4, Rw, cob::emcy + n);
  od.add(od::error_behaviour, 0, 1, Const, 1);
  od.add(od::error_behaviour, 1, 1, Rw, prof.error_behaviour);
}

void SimDrive::Impl::add_pdo_objects() {
  const std::uint8_t n = prm.node;
  // PDO defaults like a typical drive: RPDO1 controlword, RPDO2 controlword + mode,
  // TPDO1 statusword, TPDO2 statusword + mode display; PDO 3 and 4 invalid and empty.
  for (std::uint16_t k = 0; k < 4; ++k) {
    const std::uint32_t valid = k < 2 ? 0 : cob::invalid;
    const auto rc = static_cast<std::uint16_t>(od::rpdo_comm + k), tc = static_cast<std::uint16_t>(od::tpdo_comm + k);
    od.add(rc, 0, 1, Const, 2);
    od.add(rc, 1, 4, Rw, valid | (cob::rpdo1 + 0x100u * k + n));
    od.add(rc, 2, 1, Rw, 255);
    od.add(tc, 0, 1, Const, 5);
    // Bit 30 set: no RTR allowed, since the drive answers no remote frames (CiA 301, 0x1800 sub 1).
    od.add(tc, 1, 4, Rw, valid | 0x40000000u | (cob::tpdo1 + 0x100u * k + n));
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
}

// The manufacturer's user data and CiA 402's device profile area (0x6000 ..).
void SimDrive::Impl::add_drive_objects() {
  od.add_domain(0x2000, 0);  // "user data", for segmented transfers
  od.add(od::abort_connection, 0, 2, Rw, static_cast<std::uint16_t>(prof.abort_connection));
  od.add(od::error_code, 0, 2, Ro, 0, true);
  od.add(od::controlword, 0, 2, Rw, 0, true);
  od.add(od::statusword, 0, 2, Ro, 0, true);
  const auto to_counts = [&](double rad) {
    return static_cast<std::uint32_t>(std::clamp(std::lround(rad / motion.rad_per_count()), 1L, 0xFFFFFFFFL));
  };
  od.add(od::quick_stop_option, 0, 2, Rw, static_cast<std::uint16_t>(prof.quick_stop_option));
  od.add(od::halt_option, 0, 2, Rw, static_cast<std::uint16_t>(prof.halt_option));
  od.add(od::fault_reaction_option, 0, 2, Rw, static_cast<std::uint16_t>(prof.fault_reaction_option));
  od.add(od::profile_deceleration, 0, 4, Rw, to_counts(prof.profile_deceleration), true);
  od.add(od::quick_stop_deceleration, 0, 4, Rw, to_counts(prof.quick_stop_deceleration), true);
  od.add(od::modes_of_operation, 0, 1, Rw, 0, true);
  od.add(od::modes_display, 0, 1, Ro, 0, true);
  od.add(od::position_actual, 0, 4, Ro, 0, true);
  od.add(od::following_error_window, 0, 4, Rw, prof.following_error_window);
  od.add(od::following_error_timeout, 0, 2, Rw, prof.following_error_time);
  od.add(od::velocity_actual, 0, 4, Ro, 0, true);
  od.add(od::target_torque, 0, 2, Rw, 0, true);
  od.add(od::max_torque, 0, 2, Rw, static_cast<std::uint32_t>(std::lround(prm.max_torque / prm.rated_torque * 1000)), true);
  od.add(od::rated_torque, 0, 4, Rw, static_cast<std::uint32_t>(std::lround(prm.rated_torque * 1000)));  // rw: CiA 402
  od.add(od::torque_actual, 0, 2, Ro, 0, true);
  od.add(od::target_position, 0, 4, Rw, 0, true);
  // Homing (mode 6): method 0 (none) until written; speeds and acceleration a typical drive's defaults.
  od.add(od::home_offset, 0, 4, Rw, 0, true);
  od.add(od::homing_method, 0, 1, Rw, 0, true);
  od.add(od::homing_speeds, 0, 1, Const, 2);
  od.add(od::homing_speeds, 1, 4, Rw, to_counts(2.0), true);
  od.add(od::homing_speeds, 2, 4, Rw, to_counts(0.2), true);
  od.add(od::homing_acceleration, 0, 4, Rw, to_counts(50.0), true);
  od.add(od::torque_offset, 0, 2, Rw, 0, true);
  od.add(od::interpolation_period, 0, 1, Const, 2);
  od.add(od::interpolation_period, 1, 1, Rw, 1);
  od.add(od::interpolation_period, 2, 1, Rw, static_cast<std::uint8_t>(-3));
  od.add(od::supported_modes, 0, 4, Ro, prm.supported_modes);
}

// The objects the drive reads and writes every cycle, found once.
void SimDrive::Impl::bind_objects() {
  auto at = [this](std::uint16_t i, std::uint8_t s) { return od.find(i, s); };
  o = {.cw = at(od::controlword, 0),
       .sw = at(od::statusword, 0),
       .mode_op = at(od::modes_of_operation, 0),
       .mode_disp = at(od::modes_display, 0),
       .pos = at(od::position_actual, 0),
       .vel = at(od::velocity_actual, 0),
       .tq = at(od::torque_actual, 0),
       .target_pos = at(od::target_position, 0),
       .target_tq = at(od::target_torque, 0),
       .tq_off = at(od::torque_offset, 0),
       .max_tq = at(od::max_torque, 0),
       .err_code = at(od::error_code, 0),
       .err_reg = at(od::error_register, 0),
       .hb_time = at(od::producer_heartbeat, 0),
       .ip_value = at(od::interpolation_period, 1),
       .ip_index = at(od::interpolation_period, 2),
       .fe_window = at(od::following_error_window, 0),
       .fe_time = at(od::following_error_timeout, 0),
       .qs_option = at(od::quick_stop_option, 0),
       .hb_consumer = at(od::consumer_heartbeat, 1),
       .halt_option = at(od::halt_option, 0),
       .fault_option = at(od::fault_reaction_option, 0),
       .profile_decel = at(od::profile_deceleration, 0),
       .qs_decel = at(od::quick_stop_deceleration, 0),
       .sync_cob = at(od::sync_cob_id, 0),
       .emcy_cob = at(od::emcy_cob_id, 0),
       .cycle_period = at(od::cycle_period, 0),
       .error_behaviour = at(od::error_behaviour, 1),
       .abort_connection = at(od::abort_connection, 0),
       .history_count = at(od::error_history, 0),
       .rated = at(od::rated_torque, 0),
       .home_off = at(od::home_offset, 0),
       .homing_method = at(od::homing_method, 0),
       .homing_speed1 = at(od::homing_speeds, 1),
       .homing_speed2 = at(od::homing_speeds, 2),
       .homing_accel = at(od::homing_acceleration, 0)};
}

double SimDrive::Impl::period() const noexcept {
  const double t = o.ip_value->u32() * std::pow(10.0, static_cast<std::int8_t>(o.ip_index->u32()));
  return t > 0 ? t : 1e-3;
}

void SimDrive::Impl::refresh() noexcept {
  o.sw->set(statusword());
  o.pos->set(static_cast<std::uint32_t>(AxisScaling::saturate(reported_counts())));
  o.vel->set(static_cast<std::uint32_t>(AxisScaling::saturate(motion.velocity() / motion.rad_per_count())));
  const double pm = std::round(motion.measured_torque() / rated_torque() * 1000.0);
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
static std::uint32_t check_range(std::uint16_t index, std::uint8_t sub, std::uint32_t v) noexcept {
  const auto code = static_cast<std::int16_t>(v);
  if (index == od::interpolation_period && sub == 2) {  // 10^index s: 1 µs to 1 s
    const auto i = static_cast<std::int8_t>(v);
    return i < -6 ? ac::value_too_low : i > 0 ? ac::value_too_high : 0;
  }
  if (index == od::interpolation_period && sub == 1) return v == 0 ? ac::value_too_low : 0;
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
    case od::abort_connection:
      return code < 0 ? ac::value_too_low : code > 3 ? ac::value_too_high : 0;
    case od::error_behaviour:
      return v > 2 ? ac::value_too_high : 0;
    case od::error_history:  // only 0: clear the history
      return v != 0 ? ac::bad_value : 0;
    case od::sync_cob_id:  // a SYNC consumer: bit 30 (produce SYNC) unsupported, no 29-bit ids
      return v & 0x60000000u ? ac::bad_value : 0;
    case od::emcy_cob_id:
      return v & 0x60000000u ? ac::bad_value : 0;
    case od::homing_method:  // the methods this drive has
      return known_homing_method(static_cast<std::int8_t>(v)) ? 0 : ac::bad_value;
    case od::homing_speeds:
    case od::homing_acceleration:
    case od::rated_torque:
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
  if (index == od::modes_of_operation) return write_mode(v);
  if (const std::uint32_t r = check_range(index, sub, v)) return r;
  detail::ObjectDictionary::store(*e, data, n);
  if (index == od::controlword) controlword(static_cast<std::uint16_t>(v));
  if (index == od::producer_heartbeat) nmt.restart_heartbeat(now, v);
  if (index == od::error_history) {
    errors.clear_history();
    store_errors();
  }
  return 0;
}

std::uint32_t SimDrive::Impl::write_mode(std::uint32_t v) noexcept {
  const auto m = static_cast<std::int8_t>(v);
  if (power.last_controlword() & cw::halt) return ac::device_state;
  if (prof.refuse_mode_switch_enabled && power.state() == Cia402State::OperationEnabled &&
      m != static_cast<std::int8_t>(o.mode_op->u32()))
    return ac::device_state;
  if (!(prm.supported_modes & supported_mode_bit(m)) || (inj.refused_modes & supported_mode_bit(m))) return ac::bad_value;
  o.mode_op->set(v);
  if (inj.mode_stuck) return 0;
  if (prof.mode_switch_latency > 0) {  // 0x6061 follows later (tick())
    mode_pending = true;
    pending_mode = m;
    mode_due = now + can::Nanos{static_cast<long long>(std::llround(prof.mode_switch_latency * 1e9))};
  } else {
    o.mode_disp->set(v);
  }
  return 0;
}

void SimDrive::Impl::store_errors() noexcept {
  o.err_reg->set(errors.error_register());
  o.history_count->set(errors.history_count());
  for (std::uint8_t k = 1; k <= detail::ErrorState::kHistory; ++k) od.find(od::error_history, k)->set(errors.history(k));
}

void SimDrive::Impl::rpdo_value(Entry& e, const std::uint8_t* data, int bytes) noexcept {
  if (&e == o.mode_op) {
    write_mode(get_le(data, bytes));  // the same rules as by SDO (a refusal cannot be answered: ignored)
    return;
  }
  const std::uint32_t v = get_le(data, bytes);
  e.set(v);
  if (&e == o.cw) controlword(static_cast<std::uint16_t>(v));
}

}  // namespace lindelta::sim
