// Homing in the cycle (canopen/homing.hpp): each drive's sequence advanced by
// read() and write(), and the SDO steps it needs run on their own client,
// one request at a time, paced to the bus budget's spare time.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>

#include "lindelta/canopen/master.hpp"
#include "lindelta/canopen/objects.hpp"
#include "lindelta/canopen/sdo_abort.hpp"
#include "seconds.hpp"

namespace lindelta::canopen {

namespace {

constexpr std::uint16_t kHomingBits = sw::target_reached | sw::homing_attained | sw::homing_error;

template <std::size_t N, class... A>
void put(char (&buf)[N], fmt::format_string<A...> f, A&&... a) noexcept {
  const auto r = fmt::format_to_n(buf, N - 1, f, std::forward<A>(a)...);
  *r.out = '\0';
}

// The power stage is off: the mode may change (many drives refuse it while enabled).
bool powered_off(Cia402State s) noexcept {
  return s == Cia402State::SwitchOnDisabled || s == Cia402State::ReadyToSwitchOn || s == Cia402State::SwitchedOn ||
         s == Cia402State::Fault || s == Cia402State::NotReadyToSwitchOn;
}

const char* seen_text(std::uint16_t seen, std::uint16_t bit) noexcept { return seen & bit ? "seen" : "never"; }

}  // namespace

const char* to_string(HomingPhase p) noexcept {
  switch (p) {
    case HomingPhase::Idle: return "idle";
    case HomingPhase::Configuring: return "configuring";
    case HomingPhase::Ready: return "ready";
    case HomingPhase::Running: return "running";
    case HomingPhase::Attained: return "attained";
    case HomingPhase::Failed: return "failed";
    case HomingPhase::Restoring: return "restoring the mode";
    case HomingPhase::Done: return "done";
  }
  return "?";
}

bool Master::homing_active() const noexcept {
  for (const auto& d : drives_)
    if (d.homing_.phase != HomingPhase::Idle && d.homing_.phase != HomingPhase::Done) return true;
  return false;
}

bool Master::begin_homing(std::size_t i, can::Nanos now) noexcept {
  if (!running_ || i >= drives_.size()) return false;
  DriveProxy& d = drives_[i];
  if (d.homing_.phase != HomingPhase::Idle && d.homing_.phase != HomingPhase::Done) return false;
  const AxisConfig& a = cfg_.axes[i];
  const HomingConfig& h = cfg_.homing;
  const double cpm = d.scale_.counts_per_metre();
  const auto u32 = [](double v) { return static_cast<std::uint32_t>(std::llround(v)); };
  d.homing_ = HomingStatus{};
  d.homing_.method = a.homing_method;
  d.homing_.begin_cycle = stats_.cycles;
  d.homing_.begin_at = now;
  d.homing_.phase = HomingPhase::Configuring;
  d.cw_bits_ = 0;
  d.homing_start_ = false;
  SdoScript& s = d.script_;
  s.clear();
  s.write(od::modes_of_operation, 0, static_cast<std::uint8_t>(mode_homing), 1);
  s.await(od::modes_display, 0, static_cast<std::uint8_t>(mode_homing), 1, cfg_.mode_timeout);
  s.write(od::homing_method, 0, static_cast<std::uint8_t>(a.homing_method), 1, true);
  s.write(od::homing_speeds, 1, u32(h.search_speed * cpm), 4, true);
  s.write(od::homing_speeds, 2, u32(h.zero_speed * cpm), 4, true);
  s.write(od::homing_acceleration, 0, u32(h.acceleration * cpm), 4, true);
  // 0x607C in the drive's counts: the home position is d = home_offset + homing_offset.
  s.write(od::home_offset, 0, static_cast<std::uint32_t>(static_cast<std::int32_t>(std::llround(a.polarity * a.homing_offset * cpm))), 4, true);
  s.start();
  return true;
}

void Master::start_homing(std::size_t i) noexcept {
  if (i < drives_.size()) drives_[i].homing_start_ = true;
}

void Master::abort_homing(const char* why) noexcept {
  const can::Nanos now = bus_.now();
  for (std::size_t i = 0; i < drives_.size(); ++i) {
    DriveProxy& d = drives_[i];
    const HomingPhase p = d.homing_.phase;
    if (p != HomingPhase::Configuring && p != HomingPhase::Ready && p != HomingPhase::Running) continue;
    if (cyc_drive_ == static_cast<int>(i)) {
      cyc_sdo_.abort(abort_code::general);
      cyc_drive_ = -1;
    }
    d.script_.cancel();
    homing_fail(d, now, why);
  }
}

void Master::homing_fail(DriveProxy& d, can::Nanos now, const char* why) noexcept {
  HomingStatus& h = d.homing_;
  h.phase = HomingPhase::Failed;
  h.failed = true;
  h.end_at = now;
  h.end_cycle = stats_.cycles;
  d.cw_bits_ = 0;
  d.homing_start_ = false;
  if (!h.reason[0]) put(h.reason, "node {}: {}", d.node_, why);
}

// The edge: bit 4 high after a controlword that had it clear, the drive enabled in homing mode.
void Master::homing_write(can::Nanos now) noexcept {
  for (auto& d : drives_) {
    HomingStatus& h = d.homing_;
    if (!d.homing_start_ || h.phase != HomingPhase::Ready) continue;
    if (d.fb_.state != Cia402State::OperationEnabled || d.cw_ != cw::enable_operation) continue;
    d.cw_bits_ = cw::homing_start;
    h.phase = HomingPhase::Running;
    h.start_at = now;
    h.start_cycle = stats_.cycles + 1;  // the cycle this write() completes
    h.counts_before = d.fb_.position_counts;
    d.homing_before_ = d.fb_.statusword;
    d.homing_tpdos_ = 0;
  }
}

void Master::homing_read(can::Nanos now) noexcept {
  sdo_in_cycle_read(now);
  for (auto& d : drives_) homing_step(d, now);
}

void Master::homing_step(DriveProxy& d, can::Nanos now) noexcept {
  HomingStatus& h = d.homing_;
  switch (h.phase) {
    case HomingPhase::Configuring:
      if (d.script_.done()) {
        h.phase = HomingPhase::Ready;
        d.mode_shown_ = mode_homing;
      } else if (d.script_.failed()) {
        const SdoStep& st = d.script_.failed_step();
        char why[200];
        put(why, "homing set-up: SDO 0x{:04X}:{:02X} ({}) = {}: {} (abort code 0x{:08X}, read 0x{:X})", st.index, st.sub,
            object_name(st.index), static_cast<std::int32_t>(st.value), to_string(d.script_.failure()),
            d.script_.abort_code(), d.script_.got());
        homing_fail(d, now, why);
      }
      return;
    case HomingPhase::Ready:
      if (in_fault(d.fb_.state)) homing_fail(d, now, "drive in fault before the homing started");
      return;
    case HomingPhase::Running:
      return homing_running(d, now);
    case HomingPhase::Attained:
    case HomingPhase::Failed:
      if (powered_off(d.fb_.state) && !d.fault_reset_pending()) homing_restore(d, now);
      return;
    case HomingPhase::Restoring:
      if (d.script_.done() || d.script_.failed()) {
        h.phase = HomingPhase::Done;
        h.restored = d.script_.done();
        if (h.restored) d.mode_shown_ = mode_value(cfg_.mode);
        else if (!h.reason[0])
          put(h.reason, "node {}: mode {} not confirmed after homing (0x6060/0x6061: {})", d.node_, mode_value(cfg_.mode),
              to_string(d.script_.failure()));
      }
      return;
    default:
      return;
  }
}

void Master::homing_restore(DriveProxy& d, can::Nanos) noexcept {
  const auto mode = static_cast<std::uint8_t>(mode_value(cfg_.mode));
  SdoScript& s = d.script_;
  s.clear();
  s.write(od::modes_of_operation, 0, mode, 1);
  s.await(od::modes_display, 0, mode, 1, cfg_.mode_timeout);
  s.start();
  d.homing_.phase = HomingPhase::Restoring;
}

// Bits 10 / 12 / 13 of the TPDOs that count (homing.hpp), the drive's own
// state, and homing.timeout.
void Master::homing_running(DriveProxy& d, can::Nanos now) noexcept {
  HomingStatus& h = d.homing_;
  const std::uint16_t sw = d.fb_.statusword;
  if (d.fb_.fresh) {
    ++d.homing_tpdos_;
    const bool changed = (sw & sw::homing_error) || ((sw & sw::homing_attained) && !(d.homing_before_ & sw::homing_attained));
    if (d.homing_tpdos_ >= 2 || changed) {
      h.seen |= sw & kHomingBits;
      h.statusword = sw;
      const double t = (now - h.start_at).count() * 1e-9;
      char why[200];
      if (sw & sw::homing_error) {
        put(why, "homing error (statusword bit 13, 0x{:04X}) {:.3f} s after the start, method {} ({})", sw, t, h.method,
            describe_homing_method(h.method));
        return homing_fail(d, now, why);
      }
      if ((sw & kHomingBits) == (sw::target_reached | sw::homing_attained)) {
        h.phase = HomingPhase::Attained;
        h.attained = true;
        h.end_at = now;
        h.end_cycle = stats_.cycles;
        h.counts_after = d.fb_.position_counts;
        d.cw_bits_ = 0;
        d.homing_start_ = false;
        d.referenced_ = true;
        d.ref_note_[0] = '\0';
        return;
      }
    }
  }
  if (in_fault(d.fb_.state)) return homing_fail(d, now, "the drive went to Fault during homing");
  if (d.fb_.fresh && d.homing_tpdos_ >= 2 && d.fb_.state != Cia402State::OperationEnabled) {
    char why[160];
    put(why, "homing interrupted: the drive left Operation enabled ({})", to_string(d.fb_.state));
    return homing_fail(d, now, why);
  }
  const double t = (now - h.start_at).count() * 1e-9;
  if (t > cfg_.homing.timeout) {
    char why[200];
    put(why, "homing not attained within {:.3g} s (method {}): statusword 0x{:04X}; since the start bit 10 (target reached) "
        "{}, bit 12 (homing attained) {}, bit 13 (homing error) {}",
        cfg_.homing.timeout, h.method, h.statusword, seen_text(h.seen, sw::target_reached),
        seen_text(h.seen, sw::homing_attained), seen_text(h.seen, sw::homing_error));
    homing_fail(d, now, why);
  }
}

// ---------------------------------------------------------------- SDO in the cycle

void Master::sdo_in_cycle_read(can::Nanos now) noexcept {
  cyc_sdo_.on_time(now);
  if (cyc_drive_ < 0 || cyc_sdo_.state() == SdoState::Busy) return;
  drives_[static_cast<std::size_t>(cyc_drive_)].script_.on_result(cyc_sdo_, now);
  cyc_drive_ = -1;
}

void Master::sdo_in_cycle_write(can::Nanos now) noexcept {
  if (cyc_sdo_.has_request()) {  // a request not sent yet (full buffer), or an abort after a timeout
    if (bus_.send(cyc_sdo_.request()) == can::SendStatus::Ok) cyc_sdo_.request_sent();
    return;
  }
  if (cyc_drive_ >= 0 || stats_.cycles - cyc_last_ < static_cast<std::uint64_t>(sdo_gap_)) return;
  const std::size_t n = drives_.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = (cyc_next_ + k) % n;
    DriveProxy& d = drives_[i];
    if (!d.script_.wants_bus(now)) continue;
    cyc_sdo_.set_node(static_cast<std::uint8_t>(d.node_));
    if (!d.script_.request(cyc_sdo_, now, detail::seconds(cfg_.bus.sdo_timeout))) continue;
    cyc_drive_ = static_cast<int>(i);
    cyc_last_ = stats_.cycles;
    cyc_next_ = i + 1;
    if (bus_.send(cyc_sdo_.request()) == can::SendStatus::Ok) cyc_sdo_.request_sent();
    return;
  }
}

}  // namespace lindelta::canopen
