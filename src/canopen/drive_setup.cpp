#include "drive_setup.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "lindelta/canopen/cia402.hpp"
#include "lindelta/canopen/emcy.hpp"
#include "lindelta/canopen/interpolation_period.hpp"
#include "lindelta/canopen/objects.hpp"
#include "lindelta/canopen/units.hpp"
#include "lindelta/canopen/sdo_abort.hpp"
#include "seconds.hpp"

namespace lindelta::canopen::detail {

using namespace std::chrono_literals;

namespace {

const char* mode_name(DriveMode m) noexcept { return m == DriveMode::Csp ? "CSP (8)" : "CST (10)"; }

std::string mapping_text(const PdoMapping& m) {
  std::string s;
  for (int i = 0; i < m.count; ++i)
    s += fmt::format("{}0x{:04X}:{:02X}/{}", i ? " " : "", m.entry[i].index, m.entry[i].sub, m.entry[i].bits);
  return s.empty() ? "nothing" : s;
}

bool tolerated(std::uint32_t abort) { return abort == abort_code::no_object || abort == abort_code::no_subindex; }

}  // namespace

DriveSetup::DriveSetup(SetupLink& link, const MasterConfig& cfg, const AxisConfig& axis, double period)
    : link_(link), cfg_(cfg), ax_(axis), period_(period), n_(axis.node_id) {}

DriveSetupResult DriveSetup::run() {
  r_ = DriveSetupResult{};
  check_device_type();
  check_identity();
  clear_faults();
  check_supported_mode();
  check_rated_torque();
  set_max_torque();
  silence_pdos();
  map_pdos();
  set_interpolation_period();
  set_cycle_period();
  set_heartbeats();
  set_quick_stop();
  probe_reference();
  set_mode();
  read_feedback();
  return r_;
}

// ---------------------------------------------------------------- SDO within the bring-up

void DriveSetup::fail(BringUpFailure f, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                      const std::string& text) const {
  throw BringUpError(f, n_, index, sub, value, fmt::format("node {}: {}", n_, text));
}

std::uint32_t DriveSetup::try_read(std::uint16_t index, std::uint8_t sub, std::uint32_t& abort) {
  return link_.upload(n_, index, sub, abort);
}

std::uint32_t DriveSetup::read(std::uint16_t index, std::uint8_t sub) {
  std::uint32_t abort = 0;
  const std::uint32_t v = link_.upload(n_, index, sub, abort);
  if (abort) throw BringUpError(link_.aborted(n_, SdoDirection::Upload, index, sub, abort));
  return v;
}

std::uint32_t DriveSetup::try_write(std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes) {
  std::uint8_t b[4];
  put_le(b, value, bytes);
  std::uint32_t abort = 0;
  link_.download(n_, index, sub, {b, static_cast<std::size_t>(bytes)}, abort);
  return abort;
}

void DriveSetup::aborted(std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes,
                         std::uint32_t abort) const {
  std::uint8_t b[4];
  put_le(b, value, bytes);
  throw BringUpError(link_.aborted(n_, SdoDirection::Download, index, sub, abort, {b, static_cast<std::size_t>(bytes)}));
}

void DriveSetup::write(std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes) {
  if (const std::uint32_t abort = try_write(index, sub, value, bytes)) aborted(index, sub, value, bytes, abort);
}

// ---------------------------------------------------------------- the steps

void DriveSetup::check_device_type() {
  const std::uint32_t type = read(od::device_type, 0);
  if ((type & 0xFFFF) != device_profile_402)
    fail(BringUpFailure::DeviceTypeMismatch, od::device_type, 0, type,
         fmt::format("0x1000 device type 0x{:08X} is not a CiA 402 drive (profile {})", type, type & 0xFFFF));
}

void DriveSetup::check_identity() {
  const DriveIdentity& want = ax_.identity;
  const std::uint32_t expected[4] = {want.vendor_id, want.product_code, want.revision, want.serial};
  static constexpr const char* names[4] = {"vendor id", "product code", "revision number", "serial number"};
  for (std::uint8_t sub = 1; sub <= 4; ++sub) {
    if (!expected[sub - 1]) continue;
    const std::uint32_t have = read(od::identity, sub);
    if (have != expected[sub - 1])
      fail(BringUpFailure::IdentityMismatch, od::identity, sub, have,
           fmt::format("0x1018:{:02X} {} is 0x{:08X} but the configuration says 0x{:08X}", sub, names[sub - 1], have,
                       expected[sub - 1]));
  }
}

void DriveSetup::clear_faults() {
  std::uint32_t status = read(od::statusword, 0);
  Cia402State st = decode_state(static_cast<std::uint16_t>(status));
  if (!in_fault(st)) return;
  const can::Nanos deadline = link_.now() + seconds(cfg_.fault_reset_timeout);
  // The fault reaction runs first (the drive brakes); a reset counts only in Fault.
  while (st == Cia402State::FaultReactionActive && link_.now() <= deadline) {
    link_.pause(n_, 10ms);
    status = read(od::statusword, 0);
    st = decode_state(static_cast<std::uint16_t>(status));
  }
  std::uint32_t abort = 0;
  const std::uint32_t code = try_read(od::error_code, 0, abort);  // 0x603F may be absent: code 0
  const auto error = static_cast<std::uint16_t>(code);
  if (!cfg_.reset_faults)
    fail(BringUpFailure::DriveInFault, od::error_code, 0, error,
         fmt::format("drive in {} at bring-up: 0x603F error code 0x{:04X} ({}); not reset (reset_faults is off)",
                     to_string(st), error, describe_emcy(error)));
  // A real rising edge of bit 7: a controlword with it clear, then one with it set.
  write(od::controlword, 0, cw::disable_voltage, 2);
  write(od::controlword, 0, cw::fault_reset, 2);
  for (;;) {
    status = read(od::statusword, 0);
    st = decode_state(static_cast<std::uint16_t>(status));
    if (!in_fault(st)) break;
    link_.pause(n_, 10ms);
    if (link_.now() > deadline) {
      const std::uint32_t now_code = try_read(od::error_code, 0, abort);
      fail(BringUpFailure::FaultResetFailed, od::error_code, 0, static_cast<std::uint16_t>(now_code),
           fmt::format("fault reset failed: still in {} {:.1f} s after the reset edge, 0x603F error code 0x{:04X} ({})",
                       to_string(st), cfg_.fault_reset_timeout, static_cast<std::uint16_t>(now_code),
                       describe_emcy(static_cast<std::uint16_t>(now_code))));
    }
  }
  link_.fault_cleared(n_, error);
  write(od::controlword, 0, cw::disable_voltage, 2);  // bit 7 clear again
}

void DriveSetup::check_supported_mode() {
  const std::uint32_t modes = read(od::supported_modes, 0);
  if (!(modes & supported_mode_bit(mode_value(cfg_.mode))))
    fail(BringUpFailure::ModeUnsupported, od::supported_modes, 0, modes,
         fmt::format("drive does not support {} (0x6502 supported drive modes = 0x{:08X})", mode_name(cfg_.mode),
                     modes));
  if (ax_.encoder == EncoderKind::Incremental && !(modes & supported_mode_bit(mode_homing)))
    fail(BringUpFailure::ModeUnsupported, od::supported_modes, 0, modes,
         fmt::format("incremental encoder, but the drive has no homing mode (6) to find its reference (0x6502 "
                     "supported drive modes = 0x{:08X}): set axes[].encoder: absolute only if it is one",
                     modes));
}

// An incremental axis: is the drive still referenced (homed since its
// power-up, e.g. by an earlier run)? In homing mode its statusword says so,
// bit 12 set and 13 clear (python-canopen's is_homed() asks the same way).
void DriveSetup::probe_reference() {
  if (ax_.encoder != EncoderKind::Incremental) return;
  write(od::controlword, 0, cw::disable_voltage, 2);  // the mode changes only with the power stage off, Halt clear
  const std::uint32_t abort = try_write(od::modes_of_operation, 0, static_cast<std::uint8_t>(mode_homing), 1);
  if (abort)
    fail(BringUpFailure::ModeRefused, od::modes_of_operation, 0, abort,
         fmt::format("drive refused homing mode (6) to read its reference: SDO download 0x6060:00 aborted with 0x{:08X} ({})",
                     abort, describe_abort(abort)));
  const can::Nanos deadline = link_.now() + seconds(cfg_.mode_timeout);
  for (;;) {
    const std::uint32_t shown = read(od::modes_display, 0);
    if (static_cast<std::int8_t>(shown) == mode_homing) break;
    if (link_.now() > deadline)
      fail(BringUpFailure::ModeNotConfirmed, od::modes_display, 0, shown,
           fmt::format("homing mode (6) not confirmed: 0x6061 modes of operation display still {} after {:.1f} s",
                       static_cast<std::int8_t>(shown), cfg_.mode_timeout));
    link_.pause(n_, 10ms);
  }
  const std::uint32_t status = read(od::statusword, 0);
  r_.referenced = (status & sw::homing_attained) && !(status & sw::homing_error);
}

void DriveSetup::check_rated_torque() {
  const std::uint32_t rated_mnm = read(od::rated_torque, 0);
  const double rated = rated_mnm / 1000.0;
  if (rated_mnm == 0) fail(BringUpFailure::RatedTorqueMismatch, od::rated_torque, 0, 0, "0x6076 motor rated torque is 0");
  if (ax_.rated_torque > 0 && std::fabs(rated - ax_.rated_torque) > cfg_.rated_torque_tolerance * ax_.rated_torque)
    fail(BringUpFailure::RatedTorqueMismatch, od::rated_torque, 0, rated_mnm,
         fmt::format("0x6076 motor rated torque is {:.3f} N·m but the configuration says {:.3f} N·m", rated,
                     ax_.rated_torque));
  r_.rated_torque = rated;
}

void DriveSetup::set_max_torque() {
  if (!(ax_.max_torque > 0)) return;
  const double pm = std::clamp(std::round(ax_.max_torque / r_.rated_torque * 1000.0), 1.0, 65535.0);
  const std::uint32_t abort = try_write(od::max_torque, 0, static_cast<std::uint32_t>(pm), 2);
  if (abort && abort != abort_code::no_object)  // a drive without 0x6072 limits torque its own way
    aborted(od::max_torque, 0, static_cast<std::uint32_t>(pm), 2, abort);
}

void DriveSetup::silence_pdos() {
  // Every PDO invalid first (bit 31), so no default mapping of the drive stays on the bus.
  for (int k = 0; k < 4; ++k) {
    for (bool rx : {true, false}) {
      const auto comm = static_cast<std::uint16_t>((rx ? od::rpdo_comm : od::tpdo_comm) + k);
      const std::uint32_t id = cob::invalid | ((rx ? cob::rpdo1 : cob::tpdo1) + 0x100u * k + static_cast<std::uint32_t>(n_));
      const std::uint32_t abort = try_write(comm, 1, id, 4);
      if (abort && (k == 0 || !tolerated(abort))) aborted(comm, 1, id, 4, abort);  // PDO 2..4 may not exist
    }
  }
}

void DriveSetup::map_pdos() {
  const auto n = static_cast<std::uint32_t>(n_);
  map_pdo(true, 0, default_rpdo(cfg_.mode), cob::rpdo1 + n);
  map_pdo(false, 0, default_tpdo(), cob::tpdo1 + n);
  if (cfg_.velocity_pdo) map_pdo(false, 1, velocity_tpdo(), cob::tpdo2 + n);
}

void DriveSetup::map_pdo(bool rx, int k, const PdoMapping& m, std::uint32_t cob_id) {
  const auto comm = static_cast<std::uint16_t>((rx ? od::rpdo_comm : od::tpdo_comm) + k);
  const auto map = static_cast<std::uint16_t>((rx ? od::rpdo_map : od::tpdo_map) + k);
  const char* name = rx ? "RPDO" : "TPDO";
  // CiA 301 order: COB-ID invalid (silence_pdos), count 0, entries, count, COB-ID valid.
  write(comm, 2, 1, 1);  // synchronous, every SYNC
  std::uint32_t abort = try_write(map, 0, 0, 1);
  if (abort == abort_code::read_only || abort == abort_code::unsupported_access) {
    // A fixed mapping: acceptable only if it already is the one we need.
    PdoMapping have;
    const std::uint32_t count = read(map, 0);
    have.count = static_cast<std::uint8_t>(std::min<std::uint32_t>(8, count));
    for (int i = 0; i < have.count; ++i) {
      const std::uint32_t e = read(map, static_cast<std::uint8_t>(i + 1));
      have.entry[i] = PdoEntry::decode(e);
    }
    bool same = have.count == m.count;
    for (int i = 0; same && i < m.count; ++i) same = have.entry[i] == m.entry[i];
    if (!same)
      fail(BringUpFailure::PdoMappingRefused, map, 0, abort,
           fmt::format("{}{} mapping 0x{:04X} is read-only and holds {} instead of {}", name, k + 1, map,
                       mapping_text(have), mapping_text(m)));
  } else if (abort) {
    fail(BringUpFailure::PdoMappingRefused, map, 0, abort,
         fmt::format("SDO download 0x{:04X}:00 ({}{} mapping count) = 0: aborted with 0x{:08X} ({})", map, name, k + 1,
                     abort, describe_abort(abort)));
  } else {
    for (int i = 0; i < m.count; ++i)
      write(map, static_cast<std::uint8_t>(i + 1), m.entry[i].encoded(), 4);
    abort = try_write(map, 0, m.count, 1);
    if (abort)
      fail(BringUpFailure::PdoMappingRefused, map, 0, abort,
           fmt::format("{}{} mapping {} refused by the drive: 0x{:08X} ({})", name, k + 1, mapping_text(m), abort,
                       describe_abort(abort)));
  }
  write(comm, 1, cob_id, 4);
}

void DriveSetup::set_interpolation_period() {
  const double period = period_;
  auto ip = interpolation_period(period);
  if (!ip)
    fail(BringUpFailure::InterpolationPeriodRefused, od::interpolation_period, 1, 0,
         fmt::format("cycle period {} s cannot be expressed in 0x60C2 (value 1..255 x 10^index s)", period));
  // Many drives fix the unit (0x60C2:02, often -3): then express the period in theirs.
  const std::uint32_t abort = try_write(od::interpolation_period, 2, static_cast<std::uint8_t>(ip->index), 1);
  if (abort == abort_code::read_only || abort == abort_code::bad_value) {
    const std::uint32_t raw = read(od::interpolation_period, 2);
    const auto index = static_cast<std::int8_t>(raw);
    ip = interpolation_period(period, index);
    if (!ip)
      fail(BringUpFailure::InterpolationPeriodRefused, od::interpolation_period, 2, raw,
           fmt::format("cycle period {} s cannot be set in 0x60C2: the drive fixes its unit (0x60C2:02) at 10^{} s",
                       period, index));
  } else if (abort) {
    aborted(od::interpolation_period, 2, static_cast<std::uint8_t>(ip->index), 1, abort);
  }
  write(od::interpolation_period, 1, ip->value, 1);
}

void DriveSetup::set_cycle_period() {
  const auto us = static_cast<std::uint32_t>(std::lround(period_ * 1e6));
  const std::uint32_t abort = try_write(od::cycle_period, 0, us, 4);
  if (abort && abort != abort_code::no_object) aborted(od::cycle_period, 0, us, 4, abort);
}

void DriveSetup::set_heartbeats() {
  const BusConfig& b = cfg_.bus;
  write(od::producer_heartbeat, 0, static_cast<std::uint32_t>(std::lround(b.heartbeat_period * 1e3)), 2);
  if (!cfg_.produce_heartbeat || !(b.heartbeat_period > 0)) return;
  // Read before write: an entry already watching the master is reused, else the first
  // unused one (node or time 0), else sub 1; release() puts back what was there.
  std::uint32_t abort = 0;
  const std::uint32_t count = try_read(od::consumer_heartbeat, 0, abort);
  if (abort && tolerated(abort)) return;  // the drive has no heartbeat consumer
  if (abort) aborted(od::consumer_heartbeat, 0, 0, 1, abort);
  const auto master = static_cast<std::uint32_t>(cfg_.master_node);
  std::uint8_t chosen = 0, unused = 0;
  std::uint32_t before = 0, unused_before = 0, first_before = 0;
  for (std::uint32_t sub = 1; sub <= std::min<std::uint32_t>(count, 127) && !chosen; ++sub) {
    const std::uint32_t v = read(od::consumer_heartbeat, static_cast<std::uint8_t>(sub));
    if (sub == 1) first_before = v;
    if (((v >> 16) & 0xFF) == master) {
      chosen = static_cast<std::uint8_t>(sub);
      before = v;
    } else if (!unused && (((v >> 16) & 0xFF) == 0 || (v & 0xFFFF) == 0)) {
      unused = static_cast<std::uint8_t>(sub);
      unused_before = v;
    }
  }
  if (!chosen) {
    chosen = unused ? unused : 1;
    before = unused ? unused_before : first_before;
  }
  const auto ms = static_cast<std::uint32_t>(std::min(65535L, std::lround(b.heartbeat_timeout * 1e3)));
  const std::uint32_t entry = master << 16 | ms;
  if (before == entry) return;
  link_.consumer_changed(n_, chosen, before);
  // An active entry is switched off first: some drives refuse to change one in place.
  if ((before & 0xFFFF) && ((before >> 16) & 0xFF)) write(od::consumer_heartbeat, chosen, 0, 4);
  write(od::consumer_heartbeat, chosen, entry, 4);
}

void DriveSetup::set_quick_stop() {
  const QuickStopConfig& q = cfg_.quick_stop;
  if (q.option_code) {
    const auto code = static_cast<std::uint16_t>(*q.option_code);
    const std::uint32_t abort = try_write(od::quick_stop_option, 0, code, 2);
    if (abort)
      fail(BringUpFailure::QuickStopRefused, od::quick_stop_option, 0, abort,
           fmt::format("drive refused quick stop option code {}: SDO download 0x605A:00 aborted with 0x{:08X} ({})",
                       *q.option_code, abort, describe_abort(abort)));
    const std::uint32_t back = read(od::quick_stop_option, 0);
    if (static_cast<std::int16_t>(back) != *q.option_code)
      fail(BringUpFailure::QuickStopRefused, od::quick_stop_option, 0, back,
           fmt::format("0x605A quick stop option code reads back {} after writing {}", static_cast<std::int16_t>(back),
                       *q.option_code));
  }
  if (q.deceleration > 0) {
    const AxisScaling scale{ax_.counts_per_rev, ax_.pulley_radius, ax_.polarity, ax_.home_offset, r_.rated_torque};
    const auto counts = static_cast<std::uint32_t>(std::lround(q.deceleration * scale.counts_per_metre()));
    const std::uint32_t abort = try_write(od::quick_stop_deceleration, 0, counts, 4);
    if (abort)
      fail(BringUpFailure::QuickStopRefused, od::quick_stop_deceleration, 0, abort,
           fmt::format("drive refused quick stop deceleration {} counts/s² ({} m/s²): SDO download 0x6085:00 aborted "
                       "with 0x{:08X} ({})",
                       counts, q.deceleration, abort, describe_abort(abort)));
    const std::uint32_t back = read(od::quick_stop_deceleration, 0);
    if (back != counts)
      fail(BringUpFailure::QuickStopRefused, od::quick_stop_deceleration, 0, back,
           fmt::format("0x6085 quick stop deceleration reads back {} counts/s² after writing {}", back, counts));
  }
}

void DriveSetup::set_mode() {
  // Only with Halt clear (controlword 0: disable voltage), then confirmed by 0x6061.
  write(od::controlword, 0, cw::disable_voltage, 2);
  const DriveMode mode = cfg_.mode;
  const auto want = mode_value(mode);
  const std::uint32_t abort = try_write(od::modes_of_operation, 0, static_cast<std::uint8_t>(want), 1);
  if (abort)
    fail(BringUpFailure::ModeRefused, od::modes_of_operation, 0, abort,
         fmt::format("drive refused mode {}: SDO download 0x6060:00 aborted with 0x{:08X} ({})", mode_name(mode), abort,
                     describe_abort(abort)));
  const can::Nanos deadline = link_.now() + seconds(cfg_.mode_timeout);
  for (;;) {
    const std::uint32_t shown = read(od::modes_display, 0);
    if (static_cast<std::int8_t>(shown) == want) return;
    if (link_.now() > deadline)
      fail(BringUpFailure::ModeNotConfirmed, od::modes_display, 0, shown,
           fmt::format("mode {} not confirmed: 0x6061 modes of operation display still {} after {:.1f} s",
                       mode_name(mode), static_cast<std::int8_t>(shown), cfg_.mode_timeout));
    link_.pause(n_, 10ms);
  }
}

void DriveSetup::read_feedback() {
  r_.position_counts = static_cast<std::int32_t>(read(od::position_actual, 0));
  r_.statusword = static_cast<std::uint16_t>(read(od::statusword, 0));
}

}  // namespace lindelta::canopen::detail
