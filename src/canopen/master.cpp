#include "lindelta/canopen/master.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "lindelta/canopen/sdo_abort.hpp"

namespace lindelta::canopen {
namespace {

using namespace std::chrono_literals;

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  return buf;
}

// A node sent a boot-up while we configured it: everything written so far is gone.
struct NodeRebooted {
  int node;
};

can::Nanos seconds(double s) { return can::Nanos{static_cast<long long>(std::llround(s * 1e9))}; }

const char* object_name(std::uint16_t i) noexcept {
  if (i >= 0x1400 && i <= 0x1403) return "RPDO communication";
  if (i >= 0x1600 && i <= 0x1603) return "RPDO mapping";
  if (i >= 0x1800 && i <= 0x1803) return "TPDO communication";
  if (i >= 0x1A00 && i <= 0x1A03) return "TPDO mapping";
  switch (i) {
    case od::device_type: return "device type";
    case od::error_register: return "error register";
    case od::cycle_period: return "communication cycle period";
    case od::device_name: return "device name";
    case od::consumer_heartbeat: return "consumer heartbeat time";
    case od::producer_heartbeat: return "producer heartbeat time";
    case od::identity: return "identity";
    case od::error_code: return "error code";
    case od::controlword: return "controlword";
    case od::statusword: return "statusword";
    case od::modes_of_operation: return "modes of operation";
    case od::modes_display: return "modes of operation display";
    case od::position_actual: return "position actual value";
    case od::velocity_actual: return "velocity actual value";
    case od::target_torque: return "target torque";
    case od::max_torque: return "max torque";
    case od::rated_torque: return "motor rated torque";
    case od::torque_actual: return "torque actual value";
    case od::target_position: return "target position";
    case od::torque_offset: return "torque offset";
    case od::interpolation_period: return "interpolation time period";
    case od::supported_modes: return "supported drive modes";
    default: return "object";
  }
}

const char* mode_name(DriveMode m) noexcept { return m == DriveMode::Csp ? "CSP (8)" : "CST (10)"; }

std::string mapping_text(const PdoMapping& m) {
  std::string s;
  for (int i = 0; i < m.count; ++i)
    s += format("%s0x%04X:%02X/%d", i ? " " : "", m.entry[i].index, m.entry[i].sub, m.entry[i].bits);
  return s.empty() ? "nothing" : s;
}

}  // namespace

Master::Master(can::Bus& bus, MasterConfig config) : bus_(bus), cfg_(std::move(config)) {
  validate(cfg_);
  period_ = 1.0 / cfg_.cycle_rate;
  drives_.resize(cfg_.axes.size());
  by_node_.fill(-1);
  for (std::size_t i = 0; i < cfg_.axes.size(); ++i) {
    const AxisConfig& a = cfg_.axes[i];
    by_node_[a.node_id] = static_cast<std::int8_t>(i);
    DriveProxy& d = drives_[i];
    d.node_ = a.node_id;
    d.mode_ = cfg_.mode;
    d.scale_ = {a.counts_per_rev, a.pulley_radius, a.polarity, a.home_offset, a.rated_torque};
    d.max_torque_ = a.max_torque > 0 ? a.max_torque : std::numeric_limits<double>::infinity();
    d.velocity_pdo_ = cfg_.velocity_pdo;
    d.not_following_limit_ = std::max(1, cfg_.not_following_cycles);
    d.pdo_timeout_limit_ = std::max(1, cfg_.bus.pdo_timeout_cycles);
    const double hb = a.heartbeat_timeout > 0 ? a.heartbeat_timeout : cfg_.bus.heartbeat_timeout;
    d.hb_timeout_ = cfg_.bus.heartbeat_period > 0 ? seconds(hb) : can::Nanos{0};
    d.reset_timeout_ = seconds(cfg_.fault_reset_timeout);
  }
  PdoLayout layout;
  layout.rpdo_bytes = {default_rpdo(cfg_.mode).bytes(), 0, 0, 0};
  layout.tpdo_bytes = {default_tpdo().bytes(), cfg_.velocity_pdo ? velocity_tpdo().bytes() : 0, 0, 0};
  budget_ = bus_budget(layout, static_cast<int>(drives_.size()), cfg_.cycle_rate, cfg_.bus.bitrate);
  if (!budget_.fits())
    throw std::invalid_argument(format(
        "CANopen master: bus budget: %zu drives%s at %g Hz need %d bits per cycle worst case, %.0f %% of %d bit/s "
        "(lower the cycle rate%s)",
        drives_.size(), cfg_.velocity_pdo ? " with a velocity TPDO" : "", cfg_.cycle_rate, budget_.bits_worst,
        budget_.load_worst * 100, cfg_.bus.bitrate, cfg_.velocity_pdo ? " or drop the velocity TPDO" : ""));
}

DriveProxy* Master::find(int node) noexcept {
  if (node < 1 || node > 127 || by_node_[node] < 0) return nullptr;
  return &drives_[by_node_[node]];
}

// ---------------------------------------------------------------- per cycle

void Master::dispatch(const can::Frame& f, can::Nanos now) noexcept {
  ++stats_.frames;
  if (f.error) {
    const can::BusErrors e = can::decode_error(f);
    ++stats_.error_frames;
    auto& b = stats_.bus;
    b.tx_timeout |= e.tx_timeout; b.lost_arbitration |= e.lost_arbitration; b.rx_overflow |= e.rx_overflow;
    b.tx_overflow |= e.tx_overflow; b.warning |= e.warning; b.error_passive |= e.error_passive;
    b.protocol |= e.protocol; b.transceiver |= e.transceiver; b.no_ack |= e.no_ack; b.bus_off |= e.bus_off;
    b.bus_error |= e.bus_error; b.restarted |= e.restarted;
    b.tx_error_count = e.tx_error_count; b.rx_error_count = e.rx_error_count;
    if (e.bus_off) stats_.bus_off = true;
    if (e.restarted) stats_.bus_off = false;
    return;
  }
  if (f.extended || f.rtr) {
    ++stats_.unexpected;
    return;
  }
  const CobInfo c = classify(f.id);
  DriveProxy* d = find(c.node);
  auto malformed = [&] {
    ++stats_.malformed;
    if (!d->health_.malformed)
      d->set_reason("node %d: malformed frame 0x%03X with %d data bytes", d->node_, f.id, f.len);
    d->health_.malformed = true;
  };
  switch (c.function) {
    case Function::Tpdo1:
      if (!d) break;
      if (f.len != 8) return malformed();
      return d->on_tpdo1(f, period_);
    case Function::Tpdo2:
      if (!d || !cfg_.velocity_pdo) break;
      if (f.len != 4) return malformed();
      return d->on_tpdo2(f);
    case Function::Heartbeat: {
      if (!d) break;
      if (f.len != 1) return malformed();
      const auto st = static_cast<NmtState>(f.data[0] & 0x7F);
      d->last_hb_ = now;
      d->nmt_ = st;
      if (st == NmtState::BootUp) {
        d->booted_ = true;
        ++d->boots_;
      }
      if (running_ && st != NmtState::Operational) {
        if (!d->health_.rebooted)
          d->set_reason("node %d: NMT state %s while running", d->node_, to_string(st));
        d->health_.rebooted = true;
      }
      return;
    }
    case Function::Emcy: {
      if (!d) break;
      Emcy e;
      if (!decode_emcy(f, e)) return malformed();
      return d->on_emcy(e);
    }
    case Function::SdoTx:
      if (d && sdo_.state() == SdoState::Busy && sdo_.node() == c.node) return sdo_.on_frame(f, now);
      break;
    default:
      break;
  }
  ++stats_.unexpected;
}

void Master::read(can::Nanos now) noexcept {
  for (auto& d : drives_) d.fb_.fresh = false;
  can::Frame f;
  for (int n = 0; n < 4096; ++n) {
    const can::RecvStatus s = bus_.poll(f);
    if (s == can::RecvStatus::Error) ++stats_.rx_errors;
    if (s != can::RecvStatus::Ok) break;
    dispatch(f, now);
  }
  for (auto& d : drives_) d.check(now, running_);
}

void Master::write(can::Nanos now) noexcept {
  if (!running_) return;
  for (auto& d : drives_) {
    const can::SendStatus s = bus_.send(d.make_rpdo(period_, now));
    if (s == can::SendStatus::BufferFull) ++stats_.tx_full;
    else if (s == can::SendStatus::Error) ++stats_.tx_errors;
  }
  const can::SendStatus s = bus_.send(can::make_frame(cob::sync, 0));
  if (s == can::SendStatus::BufferFull) ++stats_.tx_full;
  else if (s == can::SendStatus::Error) ++stats_.tx_errors;
  for (auto& d : drives_) ++d.syncs_since_tpdo_;
  ++stats_.cycles;
  if (cfg_.produce_heartbeat && cfg_.bus.heartbeat_period > 0 && now >= next_hb_) {
    const can::SendStatus h =
        bus_.send(can::make_frame(cob::heartbeat + static_cast<std::uint32_t>(cfg_.master_node), 1,
                                  {static_cast<std::uint8_t>(NmtState::Operational)}));
    if (h == can::SendStatus::BufferFull) ++stats_.tx_full;
    const can::Nanos p{static_cast<long long>(std::llround(cfg_.bus.heartbeat_period * 1e9))};
    next_hb_ += p;  // fixed rate; after a stall, restart from now rather than burst
    if (next_hb_ <= now) next_hb_ = now + p;
  }
}

bool Master::all_enabled() const noexcept {
  for (const auto& d : drives_)
    if (!d.enabled()) return false;
  return true;
}

bool Master::healthy() const noexcept {
  if (stats_.bus_off) return false;
  for (const auto& d : drives_)
    if (!d.healthy()) return false;
  return true;
}

const char* Master::reason() const noexcept {
  if (stats_.bus_off) return "CAN bus-off";
  for (const auto& d : drives_)
    if (!d.healthy()) return d.reason();
  return "";
}

void Master::nmt(NmtCommand c, std::uint8_t node) noexcept {
  bus_.send(can::make_frame(cob::nmt, 2, {static_cast<std::uint8_t>(c), node}));
}

// ---------------------------------------------------------------- set-up (blocking)

void Master::send_blocking(const can::Frame& f, const char* what) {
  const can::Nanos deadline = bus_.now() + seconds(cfg_.bus.sdo_timeout);
  for (;;) {
    const can::SendStatus s = bus_.send(f);
    if (s == can::SendStatus::Ok) return;
    if (s == can::SendStatus::Error) throw std::runtime_error(format("CANopen %s: %s: send failed", bus_.name(), what));
    if (bus_.now() > deadline)
      throw std::runtime_error(format("CANopen %s: %s: transmit buffer stayed full for %.0f ms", bus_.name(), what,
                                      cfg_.bus.sdo_timeout * 1e3));
    can::Frame g;  // ENOBUFS: let the queue drain while handling what comes in
    if (bus_.receive(g, 1ms) == can::RecvStatus::Ok) dispatch(g, bus_.now());
  }
}

void Master::run_sdo(int node, const char* what) {
  while (sdo_.state() == SdoState::Busy || sdo_.has_request()) {
    if (sdo_.has_request()) {
      const can::SendStatus s = bus_.send(sdo_.request());
      if (s == can::SendStatus::Ok) sdo_.request_sent();
      else if (s == can::SendStatus::Error)
        throw std::runtime_error(format("node %d: %s: send failed on %s", node, what, bus_.name()));
    }
    if (sdo_.state() != SdoState::Busy) break;
    can::Frame f;
    const can::RecvStatus r = bus_.receive(f, 1ms);
    if (r == can::RecvStatus::Ok) dispatch(f, bus_.now());
    else if (r == can::RecvStatus::Error)
      throw std::runtime_error(format("node %d: %s: receive failed on %s", node, what, bus_.name()));
    sdo_.on_time(bus_.now());
    if (guard_node_ == node && find(node)->boots_ != guard_boots_) {
      sdo_.abort(abort_code::general);
      sdo_.request_sent();  // the rebooted node has no transfer to abort
      throw NodeRebooted{node};
    }
  }
  if (sdo_.state() == SdoState::TimedOut)
    throw std::runtime_error(format("node %d: %s: no SDO answer within %.0f ms", node, what, cfg_.bus.sdo_timeout * 1e3));
  if (sdo_.state() == SdoState::Aborted && !sdo_.aborted_by_server())
    throw std::runtime_error(format("node %d: %s: bad SDO answer, aborted with 0x%08X (%s)", node, what,
                                    sdo_.abort_code(), describe_abort(sdo_.abort_code())));
}

std::vector<std::uint8_t> Master::sdo_upload(int node, std::uint16_t index, std::uint8_t sub) {
  const std::string what = format("SDO upload 0x%04X:%02X (%s)", index, sub, object_name(index));
  sdo_.set_node(static_cast<std::uint8_t>(node));
  if (!sdo_.start_upload(index, sub, bus_.now(), seconds(cfg_.bus.sdo_timeout)))
    throw std::logic_error(format("node %d: %s: SDO client busy", node, what.c_str()));
  run_sdo(node, what.c_str());
  if (sdo_.state() == SdoState::Aborted)
    throw std::runtime_error(format("node %d: %s: aborted by the drive with 0x%08X (%s)", node, what.c_str(),
                                    sdo_.abort_code(), describe_abort(sdo_.abort_code())));
  auto d = sdo_.data();
  return {d.begin(), d.end()};
}

std::uint32_t Master::sdo_read_u32(int node, std::uint16_t index, std::uint8_t sub) {
  const auto v = sdo_upload(node, index, sub);
  if (v.empty() || v.size() > 4)
    throw std::runtime_error(format("node %d: SDO upload 0x%04X:%02X (%s): %zu bytes, expected 1..4", node, index, sub,
                                    object_name(index), v.size()));
  std::uint32_t x = 0;
  for (std::size_t i = 0; i < v.size(); ++i) x |= std::uint32_t(v[i]) << (8 * i);
  return x;
}

void Master::sdo_download(int node, std::uint16_t index, std::uint8_t sub, std::span<const std::uint8_t> data) {
  const std::string what = format("SDO download 0x%04X:%02X (%s)", index, sub, object_name(index));
  sdo_.set_node(static_cast<std::uint8_t>(node));
  if (!sdo_.start_download(index, sub, data, bus_.now(), seconds(cfg_.bus.sdo_timeout)))
    throw std::invalid_argument(format("node %d: %s: %zu bytes (1..%zu allowed)", node, what.c_str(), data.size(),
                                       SdoClient::capacity));
  run_sdo(node, what.c_str());
  if (sdo_.state() == SdoState::Aborted)
    throw std::runtime_error(format("node %d: %s: aborted by the drive with 0x%08X (%s)", node, what.c_str(),
                                    sdo_.abort_code(), describe_abort(sdo_.abort_code())));
}

std::uint32_t Master::sdo_try_write(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes) {
  std::uint8_t b[4];
  put_le(b, value, bytes);
  const std::string what = format("SDO download 0x%04X:%02X (%s)", index, sub, object_name(index));
  sdo_.set_node(static_cast<std::uint8_t>(node));
  if (!sdo_.start_download(index, sub, {b, static_cast<std::size_t>(bytes)}, bus_.now(), seconds(cfg_.bus.sdo_timeout)))
    throw std::logic_error(format("node %d: %s: SDO client busy", node, what.c_str()));
  run_sdo(node, what.c_str());
  return sdo_.state() == SdoState::Aborted ? sdo_.abort_code() : 0;
}

void Master::sdo_write(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes) {
  const std::uint32_t ac = sdo_try_write(node, index, sub, value, bytes);
  if (ac)
    throw std::runtime_error(format("node %d: SDO download 0x%04X:%02X (%s) = 0x%X: aborted by the drive with 0x%08X (%s)",
                                    node, index, sub, object_name(index), value, ac, describe_abort(ac)));
}

void Master::map_pdo(DriveProxy& d, bool rx, int k, const PdoMapping& m, std::uint32_t cob_id) {
  const int n = d.node_;
  const auto comm = static_cast<std::uint16_t>((rx ? od::rpdo_comm : od::tpdo_comm) + k);
  const auto map = static_cast<std::uint16_t>((rx ? od::rpdo_map : od::tpdo_map) + k);
  const char* name = rx ? "RPDO" : "TPDO";
  // CiA 301 order: COB-ID invalid (done by the caller), count 0, entries, count, COB-ID valid.
  sdo_write(n, comm, 2, 1, 1);  // synchronous, every SYNC
  const std::uint32_t ac = sdo_try_write(n, map, 0, 0, 1);
  if (ac == abort_code::read_only || ac == abort_code::unsupported_access) {
    // A fixed mapping: acceptable only if it already is the one we need.
    PdoMapping have;
    have.count = static_cast<std::uint8_t>(std::min<std::uint32_t>(8, sdo_read_u32(n, map, 0)));
    for (int i = 0; i < have.count; ++i) have.entry[i] = PdoEntry::decode(sdo_read_u32(n, map, static_cast<std::uint8_t>(i + 1)));
    bool same = have.count == m.count;
    for (int i = 0; same && i < m.count; ++i) same = have.entry[i] == m.entry[i];
    if (!same)
      throw std::runtime_error(format("node %d: %s%d mapping 0x%04X is read-only and holds %s instead of %s", n, name,
                                      k + 1, map, mapping_text(have).c_str(), mapping_text(m).c_str()));
  } else if (ac) {
    throw std::runtime_error(format("node %d: SDO download 0x%04X:00 (%s%d mapping count) = 0: aborted with 0x%08X (%s)",
                                    n, map, name, k + 1, ac, describe_abort(ac)));
  } else {
    for (int i = 0; i < m.count; ++i) sdo_write(n, map, static_cast<std::uint8_t>(i + 1), m.entry[i].encoded(), 4);
    const std::uint32_t ac2 = sdo_try_write(n, map, 0, m.count, 1);
    if (ac2)
      throw std::runtime_error(format("node %d: %s%d mapping %s refused by the drive: 0x%08X (%s)", n, name, k + 1,
                                      mapping_text(m).c_str(), ac2, describe_abort(ac2)));
  }
  sdo_write(n, comm, 1, cob_id, 4);
}

void Master::configure_drive(DriveProxy& d) {
  const int n = d.node_;
  const std::uint32_t type = sdo_read_u32(n, od::device_type, 0);
  if ((type & 0xFFFF) != device_profile_402)
    throw std::runtime_error(format("node %d: 0x1000 device type 0x%08X is not a CiA 402 drive (profile %u)", n, type,
                                    type & 0xFFFF));
  const std::uint32_t modes = sdo_read_u32(n, od::supported_modes, 0);
  if (!(modes & supported_mode_bit(mode_value(cfg_.mode))))
    throw std::runtime_error(format("node %d: drive does not support %s (0x6502 supported drive modes = 0x%08X)", n,
                                    mode_name(cfg_.mode), modes));
  const std::uint32_t rated_mnm = sdo_read_u32(n, od::rated_torque, 0);
  const double rated = rated_mnm / 1000.0;
  const AxisConfig& ax = cfg_.axes[by_node_[n]];
  if (rated_mnm == 0) throw std::runtime_error(format("node %d: 0x6076 motor rated torque is 0", n));
  if (ax.rated_torque > 0 && std::fabs(rated - ax.rated_torque) > cfg_.rated_torque_tolerance * ax.rated_torque)
    throw std::runtime_error(format("node %d: 0x6076 motor rated torque is %.3f N·m but the configuration says %.3f N·m",
                                    n, rated, ax.rated_torque));
  d.scale_.rated_torque = rated;
  if (ax.max_torque > 0) {
    const double pm = std::clamp(std::round(ax.max_torque / rated * 1000.0), 1.0, 65535.0);
    const std::uint32_t ac = sdo_try_write(n, od::max_torque, 0, static_cast<std::uint32_t>(pm), 2);
    if (ac && ac != abort_code::no_object)
      throw std::runtime_error(format("node %d: SDO download 0x6072:00 (max torque) = %.0f per mille: aborted with 0x%08X (%s)",
                                      n, pm, ac, describe_abort(ac)));
  }
  // Silence every PDO first (bit 31), so no default mapping of the drive stays on the bus.
  for (int k = 0; k < 4; ++k) {
    for (bool rx : {true, false}) {
      const auto comm = static_cast<std::uint16_t>((rx ? od::rpdo_comm : od::tpdo_comm) + k);
      const std::uint32_t id = (rx ? cob::rpdo1 : cob::tpdo1) + 0x100u * k + n;
      const std::uint32_t ac = sdo_try_write(n, comm, 1, cob::invalid | id, 4);
      if (ac && (k == 0 || (ac != abort_code::no_object && ac != abort_code::no_subindex)))
        throw std::runtime_error(format("node %d: SDO download 0x%04X:01 (%s%d COB-ID invalid): aborted with 0x%08X (%s)",
                                        n, comm, rx ? "RPDO" : "TPDO", k + 1, ac, describe_abort(ac)));
    }
  }
  map_pdo(d, true, 0, default_rpdo(cfg_.mode), cob::rpdo1 + n);
  map_pdo(d, false, 0, default_tpdo(), cob::tpdo1 + n);
  if (cfg_.velocity_pdo) map_pdo(d, false, 1, velocity_tpdo(), cob::tpdo2 + n);
  // 0x60C2: period = value · 10^index s, the coarsest unit that represents it exactly.
  int index = 0;
  long value = 0;
  for (int e = 0; e >= -6; --e) {
    const double v = period_ * std::pow(10.0, -e);
    if (std::fabs(v - std::round(v)) < 1e-6 * std::max(1.0, v) && std::round(v) >= 1 && std::round(v) <= 255) {
      index = e;
      value = std::lround(v);
      break;
    }
  }
  if (value == 0)
    throw std::runtime_error(format("node %d: cycle period %g s cannot be expressed in 0x60C2 (value 1..255 x 10^index s)",
                                    n, period_));
  // Many drives fix the unit (0x60C2:02, often -3): then express the period in theirs.
  const std::uint32_t iac =
      sdo_try_write(n, od::interpolation_period, 2, static_cast<std::uint8_t>(static_cast<std::int8_t>(index)), 1);
  if (iac == abort_code::read_only || iac == abort_code::bad_value) {
    index = static_cast<std::int8_t>(sdo_read_u32(n, od::interpolation_period, 2));
    const double v = period_ * std::pow(10.0, -index);
    value = std::lround(v);
    if (std::fabs(v - value) > 1e-6 * std::max(1.0, v) || value < 1 || value > 255)
      throw std::runtime_error(format("node %d: cycle period %g s cannot be set in 0x60C2: the drive fixes its unit "
                                      "(0x60C2:02) at 10^%d s",
                                      n, period_, index));
  } else if (iac) {
    throw std::runtime_error(format("node %d: SDO download 0x60C2:02 (interpolation time period index): aborted with "
                                    "0x%08X (%s)",
                                    n, iac, describe_abort(iac)));
  }
  sdo_write(n, od::interpolation_period, 1, static_cast<std::uint32_t>(value), 1);
  const std::uint32_t ac = sdo_try_write(n, od::cycle_period, 0, static_cast<std::uint32_t>(std::lround(period_ * 1e6)), 4);
  if (ac && ac != abort_code::no_object)
    throw std::runtime_error(format("node %d: SDO download 0x1006:00 (communication cycle period): aborted with 0x%08X (%s)",
                                    n, ac, describe_abort(ac)));
  sdo_write(n, od::producer_heartbeat, 0, static_cast<std::uint32_t>(std::lround(cfg_.bus.heartbeat_period * 1e3)), 2);
  if (cfg_.produce_heartbeat && cfg_.bus.heartbeat_period > 0) {
    const auto ms = static_cast<std::uint32_t>(std::min(65535L, std::lround(cfg_.bus.heartbeat_timeout * 1e3)));
    const std::uint32_t hc = sdo_try_write(n, od::consumer_heartbeat, 1, std::uint32_t(cfg_.master_node) << 16 | ms, 4);
    if (hc && hc != abort_code::no_object && hc != abort_code::no_subindex)
      throw std::runtime_error(format("node %d: SDO download 0x1016:01 (consumer heartbeat time): aborted with 0x%08X (%s)",
                                      n, hc, describe_abort(hc)));
  }
  // Mode: only with Halt clear, then confirmed by 0x6061.
  sdo_write(n, od::controlword, 0, cw::disable_voltage, 2);
  const auto want = mode_value(cfg_.mode);
  const std::uint32_t mac = sdo_try_write(n, od::modes_of_operation, 0, static_cast<std::uint8_t>(want), 1);
  if (mac)
    throw std::runtime_error(format("node %d: drive refused mode %s: SDO download 0x6060:00 aborted with 0x%08X (%s)", n,
                                    mode_name(cfg_.mode), mac, describe_abort(mac)));
  const can::Nanos deadline = bus_.now() + seconds(cfg_.mode_timeout);
  std::int8_t shown = 0;
  for (;;) {
    shown = static_cast<std::int8_t>(sdo_read_u32(n, od::modes_display, 0));
    if (shown == want) break;
    if (bus_.now() > deadline)
      throw std::runtime_error(format("node %d: mode %s not confirmed: 0x6061 modes of operation display still %d after %.1f s",
                                      n, mode_name(cfg_.mode), shown, cfg_.mode_timeout));
    can::Frame f;
    const can::Nanos until = bus_.now() + 10ms;
    while (bus_.now() < until)
      if (bus_.receive(f, until - bus_.now()) == can::RecvStatus::Ok) dispatch(f, bus_.now());
  }
  const auto pos = static_cast<std::int32_t>(sdo_read_u32(n, od::position_actual, 0));
  d.fb_.position_counts = pos;
  d.fb_.position = d.scale_.to_metres(pos);
  d.fb_.statusword = static_cast<std::uint16_t>(sdo_read_u32(n, od::statusword, 0));
  d.fb_.state = decode_state(d.fb_.statusword);
}

void Master::wait_until(can::Nanos deadline, bool (Master::*done)() const) {
  can::Frame f;
  while (!(this->*done)() && bus_.now() < deadline) {
    const can::RecvStatus r = bus_.receive(f, std::min<can::Nanos>(10ms, deadline - bus_.now()));
    if (r == can::RecvStatus::Ok) dispatch(f, bus_.now());
    else if (r == can::RecvStatus::Error)
      throw std::runtime_error(format("CANopen %s: receive failed", bus_.name()));
  }
}

void Master::configure() {
  running_ = false;
  for (auto& d : drives_) {
    d.booted_ = false;
    d.nmt_ = NmtState::Unknown;
    send_blocking(can::make_frame(cob::nmt, 2, {static_cast<std::uint8_t>(NmtCommand::ResetNode),
                                                static_cast<std::uint8_t>(d.node_)}),
                  "NMT reset node");
  }
  wait_until(bus_.now() + seconds(cfg_.bus.boot_timeout), &Master::all_booted);
  std::string missing;
  for (auto& d : drives_)
    if (!d.booted_) missing += (missing.empty() ? "" : ", ") + std::to_string(d.node_);
  if (!missing.empty())
    throw std::runtime_error(format("node %s: no boot-up message within %.1f s after NMT reset node (is the drive powered "
                                    "and on %s, with the right node id and bit rate?)",
                                    missing.c_str(), cfg_.bus.boot_timeout, bus_.name()));
  for (auto& d : drives_) {
    // A node can send a boot-up after we already saw one (its power-on boot-up crossing
    // our reset on the bus): then it lost what we wrote, so configure it again.
    for (int attempt = 1;; ++attempt) {
      guard_node_ = d.node_;
      guard_boots_ = d.boots_;
      try {
        configure_drive(d);
        break;
      } catch (const NodeRebooted&) {
        if (attempt == 3) {
          guard_node_ = 0;
          throw std::runtime_error(format("node %d: rebooted during configuration %d times", d.node_, attempt));
        }
        wait_until(bus_.now() + seconds(cfg_.bus.boot_timeout), &Master::all_booted);
      }
    }
    guard_node_ = 0;
  }
}

bool Master::all_booted() const {
  return std::all_of(drives_.begin(), drives_.end(), [](const DriveProxy& d) { return d.booted_; });
}
bool Master::all_operational() const {
  return std::all_of(drives_.begin(), drives_.end(), [](const DriveProxy& d) { return d.nmt_ == NmtState::Operational; });
}

void Master::start() {
  for (auto& d : drives_)
    send_blocking(can::make_frame(cob::nmt, 2, {static_cast<std::uint8_t>(NmtCommand::Start),
                                                static_cast<std::uint8_t>(d.node_)}),
                  "NMT start");
  if (cfg_.bus.heartbeat_period > 0) {
    // The heartbeat says when each node really is operational.
    wait_until(bus_.now() + seconds(std::max(cfg_.bus.boot_timeout, 3 * cfg_.bus.heartbeat_period)), &Master::all_operational);
    for (auto& d : drives_)
      if (d.nmt_ != NmtState::Operational)
        throw std::runtime_error(format("node %d: no heartbeat in state operational after NMT start (last state: %s)",
                                        d.node_, to_string(d.nmt_)));
  }
  const can::Nanos now = bus_.now();
  for (auto& d : drives_) {
    d.last_hb_ = now;
    d.syncs_since_tpdo_ = 0;
    d.goal_ = Cia402Goal::Disabled;
    d.health_ = Health{};
    d.reason_[0] = '\0';
  }
  next_hb_ = now;
  running_ = true;
}

void Master::stop() {
  running_ = false;
  for (auto& d : drives_)
    send_blocking(can::make_frame(cob::nmt, 2, {static_cast<std::uint8_t>(NmtCommand::EnterPreOperational),
                                                static_cast<std::uint8_t>(d.node_)}),
                  "NMT enter pre-operational");
}

}  // namespace lindelta::canopen
