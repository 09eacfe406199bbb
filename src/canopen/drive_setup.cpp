#include "drive_setup.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "lindelta/canopen/interpolation_period.hpp"
#include "lindelta/canopen/sdo_abort.hpp"
#include "seconds.hpp"

namespace lindelta::canopen {

using namespace std::chrono_literals;


namespace {

constexpr std::uint16_t kQuickStopDeceleration = 0x6085;  // [position units/s²]

const char* mode_name(DriveMode m) noexcept { return m == DriveMode::Csp ? "CSP (8)" : "CST (10)"; }

std::string mapping_text(const PdoMapping& m) {
  std::string s;
  for (int i = 0; i < m.count; ++i)
    s += fmt::format("{}0x{:04X}:{:02X}/{}", i ? " " : "", m.entry[i].index, m.entry[i].sub, m.entry[i].bits);
  return s.empty() ? "nothing" : s;
}

bool tolerated(std::uint32_t abort) { return abort == abort_code::no_object || abort == abort_code::no_subindex; }

}  // namespace

DriveSetup::DriveSetup(Master& m, DriveProxy& d)
    : m_(m), d_(d), ax_(m.cfg_.axes[static_cast<std::size_t>(m.by_node_[d.node_])]), n_(d.node_) {}

bool DriveSetup::run() {
  return check_device_type() && check_identity() && clear_faults() && check_supported_mode() &&
         check_rated_torque() && set_max_torque() && silence_pdos() && map_pdos() && set_interpolation_period() &&
         set_cycle_period() && set_heartbeats() && set_quick_stop() && set_mode() && read_feedback();
}

// ---------------------------------------------------------------- SDO within the bring-up

void DriveSetup::fail(BringUpFailure f, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                      const std::string& text) const {
  throw BringUpError(f, n_, index, sub, value, fmt::format("node {}: {}", n_, text));
}

bool DriveSetup::try_read(std::uint16_t index, std::uint8_t sub, std::uint32_t& value, std::uint32_t& abort) {
  Transfer t = m_.transfer(n_, SdoDirection::Upload, index, sub);
  if (t.end == Transfer::End::Rebooted) return false;
  if (t.end == Transfer::End::Cancelled) m_.throw_cancelled(n_, index, sub);
  const auto data = m_.sdo_.data();
  if (t.end == Transfer::End::Done && (data.empty() || data.size() > 4)) t = {Transfer::End::Failed, SdoFailure::BadLength, 0};
  abort = t.end == Transfer::End::Failed && t.failure == SdoFailure::AbortedByDrive ? t.abort_code : 0;
  if (t.end == Transfer::End::Failed && !abort)
    throw BringUpError(m_.sdo_error(n_, SdoDirection::Upload, index, sub, t));
  value = abort ? 0 : get_le(data.data(), static_cast<int>(data.size()));
  return true;
}

bool DriveSetup::read(std::uint16_t index, std::uint8_t sub, std::uint32_t& value) {
  std::uint32_t abort = 0;
  if (!try_read(index, sub, value, abort)) return false;
  if (abort)
    throw BringUpError(m_.sdo_error(n_, SdoDirection::Upload, index, sub,
                                    {Transfer::End::Failed, SdoFailure::AbortedByDrive, abort}));
  return true;
}

bool DriveSetup::try_write(std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes,
                           std::uint32_t& abort) {
  std::uint8_t b[4];
  put_le(b, value, bytes);
  const std::span<const std::uint8_t> data{b, static_cast<std::size_t>(bytes)};
  const Transfer t = m_.transfer(n_, SdoDirection::Download, index, sub, data);
  if (t.end == Transfer::End::Rebooted) return false;
  if (t.end == Transfer::End::Cancelled) m_.throw_cancelled(n_, index, sub);
  abort = t.end == Transfer::End::Failed && t.failure == SdoFailure::AbortedByDrive ? t.abort_code : 0;
  if (t.end == Transfer::End::Failed && !abort)
    throw BringUpError(m_.sdo_error(n_, SdoDirection::Download, index, sub, t, data));
  return true;
}

void DriveSetup::aborted(std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes,
                         std::uint32_t abort) const {
  std::uint8_t b[4];
  put_le(b, value, bytes);
  throw BringUpError(m_.sdo_error(n_, SdoDirection::Download, index, sub, {Transfer::End::Failed, SdoFailure::AbortedByDrive, abort},
                                  {b, static_cast<std::size_t>(bytes)}));
}

bool DriveSetup::write(std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes) {
  std::uint32_t abort = 0;
  if (!try_write(index, sub, value, bytes, abort)) return false;
  if (abort) aborted(index, sub, value, bytes, abort);
  return true;
}

void DriveSetup::pause(can::Nanos t) {
  const can::Nanos until = m_.bus_.now() + t;
  while (m_.bus_.now() < until) {
    const Master::Wait w = m_.receive_one(until - m_.bus_.now());
    if (w == Master::Wait::Cancelled) m_.throw_cancelled(n_);
    m_.check(w, "waiting");
  }
}

// ---------------------------------------------------------------- the steps

bool DriveSetup::check_device_type() {
  std::uint32_t type = 0;
  if (!read(od::device_type, 0, type)) return false;
  if ((type & 0xFFFF) != device_profile_402)
    fail(BringUpFailure::DeviceTypeMismatch, od::device_type, 0, type,
         fmt::format("0x1000 device type 0x{:08X} is not a CiA 402 drive (profile {})", type, type & 0xFFFF));
  return true;
}

bool DriveSetup::check_identity() {
  const DriveIdentity& want = ax_.identity;
  const std::uint32_t expected[4] = {want.vendor_id, want.product_code, want.revision, want.serial};
  static constexpr const char* names[4] = {"vendor id", "product code", "revision number", "serial number"};
  for (std::uint8_t sub = 1; sub <= 4; ++sub) {
    if (!expected[sub - 1]) continue;
    std::uint32_t have = 0;
    if (!read(od::identity, sub, have)) return false;
    if (have != expected[sub - 1])
      fail(BringUpFailure::IdentityMismatch, od::identity, sub, have,
           fmt::format("0x1018:{:02X} {} is 0x{:08X} but the configuration says 0x{:08X}", sub, names[sub - 1], have,
                       expected[sub - 1]));
  }
  return true;
}

bool DriveSetup::clear_faults() {
  std::uint32_t status = 0;
  if (!read(od::statusword, 0, status)) return false;
  Cia402State st = decode_state(static_cast<std::uint16_t>(status));
  if (st != Cia402State::Fault && st != Cia402State::FaultReactionActive) return true;
  const can::Nanos deadline = m_.bus_.now() + detail::seconds(m_.cfg_.fault_reset_timeout);
  // The fault reaction runs first (the drive brakes); a reset counts only in Fault.
  while (st == Cia402State::FaultReactionActive && m_.bus_.now() <= deadline) {
    pause(10ms);
    if (!read(od::statusword, 0, status)) return false;
    st = decode_state(static_cast<std::uint16_t>(status));
  }
  std::uint32_t code = 0, abort = 0;
  if (!try_read(od::error_code, 0, code, abort)) return false;  // 0x603F may be absent: code 0
  const auto error = static_cast<std::uint16_t>(code);
  if (!m_.cfg_.reset_faults)
    fail(BringUpFailure::DriveInFault, od::error_code, 0, error,
         fmt::format("drive in {} at bring-up: 0x603F error code 0x{:04X} ({}); not reset (reset_faults is off)",
                     to_string(st), error, describe_emcy(error)));
  // A real rising edge of bit 7: a controlword with it clear, then one with it set.
  if (!write(od::controlword, 0, cw::disable_voltage, 2) || !write(od::controlword, 0, cw::fault_reset, 2)) return false;
  for (;;) {
    if (!read(od::statusword, 0, status)) return false;
    st = decode_state(static_cast<std::uint16_t>(status));
    if (st != Cia402State::Fault && st != Cia402State::FaultReactionActive) break;
    pause(10ms);
    if (m_.bus_.now() > deadline) {
      std::uint32_t now_code = 0;
      if (!try_read(od::error_code, 0, now_code, abort)) return false;
      fail(BringUpFailure::FaultResetFailed, od::error_code, 0, static_cast<std::uint16_t>(now_code),
           fmt::format("fault reset failed: still in {} {:.1f} s after the reset edge, 0x603F error code 0x{:04X} ({})",
                       to_string(st), m_.cfg_.fault_reset_timeout, static_cast<std::uint16_t>(now_code),
                       describe_emcy(static_cast<std::uint16_t>(now_code))));
    }
  }
  m_.cleared_.push_back({n_, error});
  return write(od::controlword, 0, cw::disable_voltage, 2);  // bit 7 clear again
}

bool DriveSetup::check_supported_mode() {
  std::uint32_t modes = 0;
  if (!read(od::supported_modes, 0, modes)) return false;
  if (!(modes & supported_mode_bit(mode_value(m_.cfg_.mode))))
    fail(BringUpFailure::ModeUnsupported, od::supported_modes, 0, modes,
         fmt::format("drive does not support {} (0x6502 supported drive modes = 0x{:08X})", mode_name(m_.cfg_.mode),
                     modes));
  return true;
}

bool DriveSetup::check_rated_torque() {
  std::uint32_t rated_mnm = 0;
  if (!read(od::rated_torque, 0, rated_mnm)) return false;
  const double rated = rated_mnm / 1000.0;
  if (rated_mnm == 0) fail(BringUpFailure::RatedTorqueMismatch, od::rated_torque, 0, 0, "0x6076 motor rated torque is 0");
  if (ax_.rated_torque > 0 && std::fabs(rated - ax_.rated_torque) > m_.cfg_.rated_torque_tolerance * ax_.rated_torque)
    fail(BringUpFailure::RatedTorqueMismatch, od::rated_torque, 0, rated_mnm,
         fmt::format("0x6076 motor rated torque is {:.3f} N·m but the configuration says {:.3f} N·m", rated,
                     ax_.rated_torque));
  d_.scale_.rated_torque = rated;
  return true;
}

bool DriveSetup::set_max_torque() {
  if (!(ax_.max_torque > 0)) return true;
  const double pm = std::clamp(std::round(ax_.max_torque / d_.scale_.rated_torque * 1000.0), 1.0, 65535.0);
  std::uint32_t abort = 0;
  if (!try_write(od::max_torque, 0, static_cast<std::uint32_t>(pm), 2, abort)) return false;
  if (abort && abort != abort_code::no_object)  // a drive without 0x6072 limits torque its own way
    aborted(od::max_torque, 0, static_cast<std::uint32_t>(pm), 2, abort);
  return true;
}

bool DriveSetup::silence_pdos() {
  // Every PDO invalid first (bit 31), so no default mapping of the drive stays on the bus.
  for (int k = 0; k < 4; ++k) {
    for (bool rx : {true, false}) {
      const auto comm = static_cast<std::uint16_t>((rx ? od::rpdo_comm : od::tpdo_comm) + k);
      const std::uint32_t id = cob::invalid | ((rx ? cob::rpdo1 : cob::tpdo1) + 0x100u * k + static_cast<std::uint32_t>(n_));
      std::uint32_t abort = 0;
      if (!try_write(comm, 1, id, 4, abort)) return false;
      if (abort && (k == 0 || !tolerated(abort))) aborted(comm, 1, id, 4, abort);  // PDO 2..4 may not exist
    }
  }
  return true;
}

bool DriveSetup::map_pdos() {
  const auto n = static_cast<std::uint32_t>(n_);
  if (!map_pdo(true, 0, default_rpdo(m_.cfg_.mode), cob::rpdo1 + n)) return false;
  if (!map_pdo(false, 0, default_tpdo(), cob::tpdo1 + n)) return false;
  return !m_.cfg_.velocity_pdo || map_pdo(false, 1, velocity_tpdo(), cob::tpdo2 + n);
}

bool DriveSetup::map_pdo(bool rx, int k, const PdoMapping& m, std::uint32_t cob_id) {
  const auto comm = static_cast<std::uint16_t>((rx ? od::rpdo_comm : od::tpdo_comm) + k);
  const auto map = static_cast<std::uint16_t>((rx ? od::rpdo_map : od::tpdo_map) + k);
  const char* name = rx ? "RPDO" : "TPDO";
  // CiA 301 order: COB-ID invalid (silence_pdos), count 0, entries, count, COB-ID valid.
  if (!write(comm, 2, 1, 1)) return false;  // synchronous, every SYNC
  std::uint32_t abort = 0;
  if (!try_write(map, 0, 0, 1, abort)) return false;
  if (abort == abort_code::read_only || abort == abort_code::unsupported_access) {
    // A fixed mapping: acceptable only if it already is the one we need.
    PdoMapping have;
    std::uint32_t count = 0;
    if (!read(map, 0, count)) return false;
    have.count = static_cast<std::uint8_t>(std::min<std::uint32_t>(8, count));
    for (int i = 0; i < have.count; ++i) {
      std::uint32_t e = 0;
      if (!read(map, static_cast<std::uint8_t>(i + 1), e)) return false;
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
      if (!write(map, static_cast<std::uint8_t>(i + 1), m.entry[i].encoded(), 4)) return false;
    if (!try_write(map, 0, m.count, 1, abort)) return false;
    if (abort)
      fail(BringUpFailure::PdoMappingRefused, map, 0, abort,
           fmt::format("{}{} mapping {} refused by the drive: 0x{:08X} ({})", name, k + 1, mapping_text(m), abort,
                       describe_abort(abort)));
  }
  return write(comm, 1, cob_id, 4);
}

bool DriveSetup::set_interpolation_period() {
  const double period = m_.period_;
  auto ip = interpolation_period(period);
  if (!ip)
    fail(BringUpFailure::InterpolationPeriodRefused, od::interpolation_period, 1, 0,
         fmt::format("cycle period {} s cannot be expressed in 0x60C2 (value 1..255 x 10^index s)", period));
  // Many drives fix the unit (0x60C2:02, often -3): then express the period in theirs.
  std::uint32_t abort = 0;
  if (!try_write(od::interpolation_period, 2, static_cast<std::uint8_t>(ip->index), 1, abort)) return false;
  if (abort == abort_code::read_only || abort == abort_code::bad_value) {
    std::uint32_t raw = 0;
    if (!read(od::interpolation_period, 2, raw)) return false;
    const auto index = static_cast<std::int8_t>(raw);
    ip = interpolation_period(period, index);
    if (!ip)
      fail(BringUpFailure::InterpolationPeriodRefused, od::interpolation_period, 2, raw,
           fmt::format("cycle period {} s cannot be set in 0x60C2: the drive fixes its unit (0x60C2:02) at 10^{} s",
                       period, index));
  } else if (abort) {
    aborted(od::interpolation_period, 2, static_cast<std::uint8_t>(ip->index), 1, abort);
  }
  return write(od::interpolation_period, 1, ip->value, 1);
}

bool DriveSetup::set_cycle_period() {
  const auto us = static_cast<std::uint32_t>(std::lround(m_.period_ * 1e6));
  std::uint32_t abort = 0;
  if (!try_write(od::cycle_period, 0, us, 4, abort)) return false;
  if (abort && abort != abort_code::no_object) aborted(od::cycle_period, 0, us, 4, abort);
  return true;
}

bool DriveSetup::set_heartbeats() {
  const BusConfig& b = m_.cfg_.bus;
  if (!write(od::producer_heartbeat, 0, static_cast<std::uint32_t>(std::lround(b.heartbeat_period * 1e3)), 2))
    return false;
  if (!m_.cfg_.produce_heartbeat || !(b.heartbeat_period > 0)) return true;
  // Read before write: an entry already watching the master is reused, else the first
  // unused one (node or time 0), else sub 1; release() puts back what was there.
  std::uint32_t count = 0, abort = 0;
  if (!try_read(od::consumer_heartbeat, 0, count, abort)) return false;
  if (abort && tolerated(abort)) return true;  // the drive has no heartbeat consumer
  if (abort) aborted(od::consumer_heartbeat, 0, 0, 1, abort);
  const auto master = static_cast<std::uint32_t>(m_.cfg_.master_node);
  std::uint8_t chosen = 0, unused = 0;
  std::uint32_t before = 0, unused_before = 0, first_before = 0;
  for (std::uint32_t sub = 1; sub <= std::min<std::uint32_t>(count, 127) && !chosen; ++sub) {
    std::uint32_t v = 0;
    if (!read(od::consumer_heartbeat, static_cast<std::uint8_t>(sub), v)) return false;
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
  if (before == entry) return true;
  auto& saved = m_.consumer_[static_cast<std::size_t>(m_.by_node_[n_])];
  saved = {chosen, before, true};
  // An active entry is switched off first: some drives refuse to change one in place.
  if ((before & 0xFFFF) && ((before >> 16) & 0xFF) && !write(od::consumer_heartbeat, chosen, 0, 4)) return false;
  return write(od::consumer_heartbeat, chosen, entry, 4);
}

bool DriveSetup::set_quick_stop() {
  const QuickStopConfig& q = m_.cfg_.quick_stop;
  if (q.option_code) {
    const auto code = static_cast<std::uint16_t>(*q.option_code);
    std::uint32_t abort = 0, back = 0;
    if (!try_write(od::quick_stop_option, 0, code, 2, abort)) return false;
    if (abort)
      fail(BringUpFailure::QuickStopRefused, od::quick_stop_option, 0, abort,
           fmt::format("drive refused quick stop option code {}: SDO download 0x605A:00 aborted with 0x{:08X} ({})",
                       *q.option_code, abort, describe_abort(abort)));
    if (!read(od::quick_stop_option, 0, back)) return false;
    if (static_cast<std::int16_t>(back) != *q.option_code)
      fail(BringUpFailure::QuickStopRefused, od::quick_stop_option, 0, back,
           fmt::format("0x605A quick stop option code reads back {} after writing {}", static_cast<std::int16_t>(back),
                       *q.option_code));
  }
  if (q.deceleration > 0) {
    const auto counts = static_cast<std::uint32_t>(std::lround(q.deceleration * d_.scale_.counts_per_metre()));
    std::uint32_t abort = 0, back = 0;
    if (!try_write(kQuickStopDeceleration, 0, counts, 4, abort)) return false;
    if (abort)
      fail(BringUpFailure::QuickStopRefused, kQuickStopDeceleration, 0, abort,
           fmt::format("drive refused quick stop deceleration {} counts/s² ({} m/s²): SDO download 0x6085:00 aborted "
                       "with 0x{:08X} ({})",
                       counts, q.deceleration, abort, describe_abort(abort)));
    if (!read(kQuickStopDeceleration, 0, back)) return false;
    if (back != counts)
      fail(BringUpFailure::QuickStopRefused, kQuickStopDeceleration, 0, back,
           fmt::format("0x6085 quick stop deceleration reads back {} counts/s² after writing {}", back, counts));
  }
  return true;
}

bool DriveSetup::set_mode() {
  // Only with Halt clear (controlword 0: disable voltage), then confirmed by 0x6061.
  if (!write(od::controlword, 0, cw::disable_voltage, 2)) return false;
  const DriveMode mode = m_.cfg_.mode;
  const auto want = mode_value(mode);
  std::uint32_t abort = 0;
  if (!try_write(od::modes_of_operation, 0, static_cast<std::uint8_t>(want), 1, abort)) return false;
  if (abort)
    fail(BringUpFailure::ModeRefused, od::modes_of_operation, 0, abort,
         fmt::format("drive refused mode {}: SDO download 0x6060:00 aborted with 0x{:08X} ({})", mode_name(mode), abort,
                     describe_abort(abort)));
  const can::Nanos deadline = m_.bus_.now() + detail::seconds(m_.cfg_.mode_timeout);
  for (;;) {
    std::uint32_t shown = 0;
    if (!read(od::modes_display, 0, shown)) return false;
    if (static_cast<std::int8_t>(shown) == want) return true;
    if (m_.bus_.now() > deadline)
      fail(BringUpFailure::ModeNotConfirmed, od::modes_display, 0, shown,
           fmt::format("mode {} not confirmed: 0x6061 modes of operation display still {} after {:.1f} s",
                       mode_name(mode), static_cast<std::int8_t>(shown), m_.cfg_.mode_timeout));
    pause(10ms);
  }
}

bool DriveSetup::read_feedback() {
  std::uint32_t pos = 0, status = 0;
  if (!read(od::position_actual, 0, pos) || !read(od::statusword, 0, status)) return false;
  d_.fb_.position_counts = static_cast<std::int32_t>(pos);
  d_.fb_.position = d_.scale_.to_metres(d_.fb_.position_counts);
  d_.fb_.statusword = static_cast<std::uint16_t>(status);
  d_.fb_.state = decode_state(d_.fb_.statusword);
  return true;
}

}  // namespace lindelta::canopen
