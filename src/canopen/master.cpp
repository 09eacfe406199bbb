#include "lindelta/canopen/master.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "lindelta/canopen/pdo.hpp"
#include "reason.hpp"
#include "seconds.hpp"

namespace lindelta::canopen {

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
    d.hb_timeout_ = cfg_.bus.heartbeat_period > 0 ? detail::seconds(hb) : can::Nanos{0};
    d.reset_timeout_ = detail::seconds(cfg_.fault_reset_timeout);
    d.encoder_ = a.encoder;
    d.referenced_ = a.encoder == EncoderKind::Absolute;
    if (!d.referenced_) detail::set_first(d.ref_note_, "not known before bring-up");
    d.jump_counts_ = cfg_.homing.jump_speed * d.scale_.counts_per_metre() * period_;
    d.mode_shown_ = mode_value(cfg_.mode);
  }
  consumer_.resize(drives_.size());
  PdoLayout layout;
  layout.rpdo_bytes = {default_rpdo(cfg_.mode).bytes(), 0, 0, 0};
  layout.tpdo_bytes = {default_tpdo().bytes(), cfg_.velocity_pdo ? velocity_tpdo().bytes() : 0, 0, 0};
  budget_ = bus_budget(layout, static_cast<int>(drives_.size()), cfg_.cycle_rate, cfg_.bus.bitrate);
  if (!budget_.fits())
    throw std::invalid_argument(fmt::format(
        "CANopen master: bus budget: {} drives{} at {} Hz need {} bits per cycle worst case, {:.0f} % of {} bit/s "
        "(lower the cycle rate{})",
        drives_.size(), cfg_.velocity_pdo ? " with a velocity TPDO" : "", cfg_.cycle_rate, budget_.bits_worst,
        budget_.load_worst * 100, cfg_.bus.bitrate, cfg_.velocity_pdo ? " or drop the velocity TPDO" : ""));
  // An expedited SDO request and its answer: two 8-byte frames, 135 bits each worst case.
  const double spare = cfg_.bus.bitrate / cfg_.cycle_rate - budget_.bits_worst;
  sdo_gap_ = spare > 0 ? std::max(1, static_cast<int>(std::ceil(270.0 / spare))) : 4;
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
      detail::set_first(d->reason_, "node {}: malformed frame 0x{:03X} with {} data bytes", d->node_, f.id, int{f.len});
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
        if (!configuring_) d->lose_reference("the drive rebooted (boot-up)");
      }
      if (running_ && st != NmtState::Operational) {
        if (st == NmtState::BootUp) {
          d->health_.boot_up = true;
          detail::set_first(d->reason_, "node {}: rebooted while running (boot-up message): its configuration is gone, "
                                        "a new bring-up configures it again", d->node_);
        } else {
          detail::set_first(d->reason_, "node {}: left NMT operational while running (heartbeat: {}): it ignores PDOs "
                                        "(an NMT error behaviour, 0x1029, e.g. after a heartbeat or SYNC event)",
                            d->node_, to_string(st));
        }
        d->health_.rebooted = true;
      }
      return;
    }
    case Function::Emcy: {
      if (!d) break;
      Emcy e;
      if (!decode_emcy(f, e)) return malformed();
      const bool in_fault = canopen::in_fault(d->fb_.state);
      const bool stops = emcy_stops(cfg_.emcy, e, in_fault);
      if (emcy_count_ < emcy_log_capacity) emcy_log_[emcy_count_] = {now, d->node_, e, stops};
      ++emcy_count_;
      return d->on_emcy(e, stops);
    }
    case Function::SdoTx:
      if (d && cyc_sdo_.state() == SdoState::Busy && cyc_sdo_.node() == c.node) return cyc_sdo_.on_frame(f, now);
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
  homing_read(now);
}

void Master::write(can::Nanos now) noexcept {
  if (!running_) return;
  homing_write(now);  // bit 4's edge goes into this cycle's RPDO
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
  sdo_in_cycle_write(now);  // after the SYNC: its answer comes within the period
  if (heartbeat_on_) produce_heartbeat(now);
}

void Master::produce_heartbeat(can::Nanos now) noexcept {
  if (now < next_hb_) return;
  const can::SendStatus h = bus_.send(can::make_frame(cob::heartbeat + static_cast<std::uint32_t>(cfg_.master_node), 1,
                                                      {static_cast<std::uint8_t>(NmtState::Operational)}));
  if (h == can::SendStatus::BufferFull) ++stats_.tx_full;
  else if (h == can::SendStatus::Error) ++stats_.tx_errors;
  const can::Nanos p = detail::seconds(cfg_.bus.heartbeat_period);
  next_hb_ += p;  // fixed rate; after a stall, restart from now rather than burst
  if (next_hb_ <= now) next_hb_ = now + p;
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

}  // namespace lindelta::canopen
