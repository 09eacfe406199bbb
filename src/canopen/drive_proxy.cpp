#include "lindelta/canopen/drive_proxy.hpp"

#include <cmath>
#include <cstdio>

#include "lindelta/canopen/pdo.hpp"
#include "reason.hpp"

namespace lindelta::canopen {

void DriveProxy::request_fault_reset() noexcept {
  goal_ = Cia402Goal::DisableVoltage;
  health_.reset_failed = false;
  if (in_fault(fb_.state)) {
    reset_phase_ = 1;
  } else {
    clear_events();
  }
}

void DriveProxy::clear_events() noexcept {
  health_.emcy = health_.emcy_warning = health_.rebooted = health_.boot_up = health_.malformed = false;
  health_.position_jump = health_.reference_lost = false;  // the reference itself stays lost until homed
  health_.reset_failed = false;
  reason_[0] = '\0';  // live conditions set it again on the next read()
  silence_reason_ = false;
}

bool DriveProxy::set_position(double d, double torque_offset_nm) noexcept {
  if (mode_ != DriveMode::Csp || !std::isfinite(d) || !std::isfinite(torque_offset_nm) || !enabled()) return false;
  user_position_ = d;
  user_offset_ = torque_offset_nm;
  return true;
}

bool DriveProxy::set_torque(double nm) noexcept {
  if (mode_ != DriveMode::Cst || !std::isfinite(nm) || !enabled()) return false;
  user_torque_ = nm;
  return true;
}

void DriveProxy::lose_reference(const char* why) noexcept {
  if (encoder_ != EncoderKind::Incremental || !referenced_) return;
  referenced_ = false;
  const auto r = fmt::format_to_n(ref_note_, sizeof ref_note_ - 1, "lost: {}", why);
  *r.out = '\0';
  health_.reference_lost = true;
  // A drive that fell silent and now says why (it rebooted): the lost reference is the cause.
  if (silence_reason_) reason_[0] = '\0';
  silence_reason_ = false;
  detail::set_first(reason_, "node {} reference lost: {}: home again", node_, why);
}

void DriveProxy::on_tpdo1(const can::Frame& f, double period) noexcept {
  const std::uint16_t before = fb_.statusword;
  fb_.statusword = static_cast<std::uint16_t>(get_le(&f.data[0], 2));
  fb_.state = decode_state(fb_.statusword);
  const auto counts = static_cast<std::int32_t>(get_le(&f.data[2], 4));
  // Bit 4 (voltage enabled) dropping where the power stage must be on: it lost its supply.
  const bool powered = fb_.state == Cia402State::SwitchedOn || fb_.state == Cia402State::OperationEnabled ||
                       fb_.state == Cia402State::QuickStopActive;
  if (have_position_ && powered && (before & sw::voltage_enabled) && !(fb_.statusword & sw::voltage_enabled))
    lose_reference("statusword bit 4: the power stage lost its voltage");
  // Homing redefines the position on purpose; otherwise a step no slider can make is a lost count.
  const int periods = syncs_since_tpdo_ > 0 ? syncs_since_tpdo_ : 1;
  if (have_position_ && jump_counts_ > 0 && homing_.phase != HomingPhase::Running &&
      std::fabs(double(counts) - double(fb_.position_counts)) > jump_counts_ * periods + 2) {
    if (!health_.position_jump)
      detail::set_first(reason_, "node {}: position jumped {} counts ({:.2f} mm) between two TPDOs, faster than {:.3g} m/s",
                        node_, std::int64_t{counts} - fb_.position_counts,
                        std::fabs(scale_.to_metres(counts) - fb_.position) * 1e3,
                        jump_counts_ / scale_.counts_per_metre() / period);
    health_.position_jump = true;
    lose_reference("the position jumped between two TPDOs");
  }
  fb_.torque_permille = static_cast<std::int16_t>(get_le(&f.data[6], 2));
  const double pos = scale_.to_metres(counts);
  if (!velocity_pdo_) {
    const int n = syncs_since_tpdo_ > 0 ? syncs_since_tpdo_ : 1;
    fb_.velocity = have_position_ ? (pos - fb_.position) / (period * n) : 0.0;
  }
  fb_.position_counts = counts;
  fb_.position = pos;
  fb_.torque = scale_.to_nm(fb_.torque_permille);
  fb_.fresh = true;
  ++fb_.tpdos;
  have_position_ = true;
  syncs_since_tpdo_ = 0;
}

void DriveProxy::on_tpdo2(const can::Frame& f) noexcept {
  fb_.velocity = scale_.to_metres_per_s(static_cast<std::int32_t>(get_le(&f.data[0], 4)));
}

void DriveProxy::on_emcy(const Emcy& e, bool stops) noexcept {
  emcy_ = e;
  // The count of an incremental encoder does not survive its sensor's fault
  // nor, on many drives, a supply that drops (mains 31xx, DC link 32xx).
  const std::uint16_t cls = e.code & 0xFF00;
  if (cls == 0x7300 || cls == 0x3100 || cls == 0x3200) {
    char why[96];
    std::snprintf(why, sizeof why, "EMCY 0x%04X %s", e.code, describe_emcy(e.code));
    lose_reference(why);
  }
  if (e.code == 0x0000) {  // error reset: the drive has no error left; a stop already begun stays
    health_.emcy_warning = false;
    return;
  }
  if (!stops) {
    health_.emcy_warning = true;
    return;
  }
  health_.emcy = true;
  detail::set_first(reason_, "node {}: EMCY 0x{:04X} {} (error register 0x{:02X})", node_, e.code, describe_emcy(e.code),
                    e.register_);
}

void DriveProxy::check(can::Nanos now, bool running) noexcept {
  const bool fault = in_fault(fb_.state);
  if (fault && !health_.fault) {
    if (reset_phase_ == 0) goal_ = Cia402Goal::DisableVoltage;  // never re-enable on its own after a fault
    detail::set_first(reason_, "node {}: drive in {} (0x603F error code 0x{:04X} {})", node_, to_string(fb_.state), emcy_.code,
               describe_emcy(emcy_.code));
  }
  health_.fault = fault;
  const bool lost = running && hb_timeout_.count() > 0 && now - last_hb_ > hb_timeout_;
  if (lost && !health_.heartbeat_lost) {
    silence_reason_ = silence_reason_ || !reason_[0];
    detail::set_first(reason_, "node {}: heartbeat lost (none for more than {:.0f} ms)", node_, hb_timeout_.count() * 1e-6);
  }
  health_.heartbeat_lost = lost;
  const bool pdo_late = running && syncs_since_tpdo_ >= pdo_timeout_limit_;
  if (pdo_late && !health_.pdo_timeout) {
    silence_reason_ = silence_reason_ || !reason_[0];
    detail::set_first(reason_, "node {}: no TPDO for {} SYNC cycles", node_, syncs_since_tpdo_);
  }
  health_.pdo_timeout = pdo_late;
  // In homing mode bits 12 and 13 mean homing attained / homing error (the master's homing watches them).
  const bool on = enabled() && running && mode_shown_ != mode_homing;
  const bool ferr = on && mode_ == DriveMode::Csp && (fb_.statusword & sw::following_error);
  if (ferr && !health_.following_error) detail::set_first(reason_, "node {}: following error (statusword bit 13)", node_);
  health_.following_error = ferr;
  not_following_cycles_ = on && !(fb_.statusword & sw::following) ? not_following_cycles_ + 1 : 0;
  const bool nf = not_following_cycles_ >= not_following_limit_;
  if (nf && !health_.not_following)
    detail::set_first(reason_, "node {}: drive does not follow the command value (statusword bit 12 clear for {} cycles)", node_,
               not_following_cycles_);
  health_.not_following = nf;
  if (health_.ok()) reason_[0] = '\0';
  if (!reason_[0]) silence_reason_ = false;
}

can::Frame DriveProxy::make_rpdo(double, can::Nanos now) noexcept {
  const Cia402State st = fb_.state;
  const bool fault = in_fault(st);
  std::uint16_t cw;
  switch (reset_phase_) {
    case 1:  // bit 7 clear first, so the next frame is a real rising edge
      cw = cw::disable_voltage;
      reset_phase_ = 2;
      break;
    case 2:
      // The edge only counts in Fault: while the fault reaction runs, keep bit 7 clear.
      if (st == Cia402State::FaultReactionActive) {
        cw = cw::disable_voltage;
        break;
      }
      cw = cw::fault_reset;
      reset_phase_ = 3;
      reset_deadline_ = now + reset_timeout_;
      break;
    case 3:
      if (!fault) {
        reset_phase_ = 0;
        clear_events();
        cw = next_controlword(st, goal_);
      } else if (now > reset_deadline_) {
        reset_phase_ = 0;
        health_.reset_failed = true;
        reason_[0] = '\0';
        silence_reason_ = false;
        detail::set_first(reason_, "node {}: fault reset failed, still in {} (error code 0x{:04X} {})", node_, to_string(st),
                   emcy_.code, describe_emcy(emcy_.code));
        cw = cw::disable_voltage;
      } else {
        cw = cw::fault_reset;
      }
      break;
    default:
      cw = next_controlword(st, goal_);
      if (cw == cw::enable_operation) cw = static_cast<std::uint16_t>(cw | cw_bits_);  // bit 4 of homing mode
  }
  // Setpoints only count once the drive is enabled and stays so; until then CSP
  // holds the actual position (so enabling never jumps) and torques are zero.
  const bool live = st == Cia402State::OperationEnabled && cw == cw::enable_operation;
  can::Frame f = can::make_frame(cob::rpdo1 + static_cast<std::uint32_t>(node_), mode_ == DriveMode::Csp ? 8 : 4);
  put_le(&f.data[0], cw, 2);
  if (mode_ == DriveMode::Csp) {
    if (!live) {
      user_position_ = fb_.position;
      user_offset_ = 0;
    }
    target_counts_ = live ? scale_.to_counts(user_position_) : fb_.position_counts;
    const double off = std::fmax(-max_torque_, std::fmin(max_torque_, user_offset_));
    torque_cmd_ = live ? scale_.to_permille(off) : 0;
    put_le(&f.data[2], static_cast<std::uint32_t>(target_counts_), 4);
    put_le(&f.data[6], static_cast<std::uint16_t>(torque_cmd_), 2);
  } else {
    if (!live) user_torque_ = 0;
    const double t = std::fmax(-max_torque_, std::fmin(max_torque_, user_torque_));
    torque_cmd_ = live ? scale_.to_permille(t) : 0;
    target_counts_ = fb_.position_counts;
    put_le(&f.data[2], static_cast<std::uint16_t>(torque_cmd_), 2);
  }
  cw_ = cw;
  return f;
}

}  // namespace lindelta::canopen
