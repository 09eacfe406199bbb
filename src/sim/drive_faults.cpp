// SimDrive's fault injection: switches tests and fault scripts flip.
#include "drive_impl.hpp"

namespace lindelta::sim {

void SimDrive::inject_fault(std::uint16_t code, bool persistent) noexcept {
  p_->fault_present = persistent;
  p_->enter_fault(code);
}
void SimDrive::clear_fault_condition() noexcept { p_->fault_present = !p_->inj.power_stage; }
void SimDrive::raise_warning(std::uint16_t code) noexcept { p_->raise_error(code); }
void SimDrive::set_power_stage(bool on) noexcept {
  if (on == p_->inj.power_stage) return;
  p_->inj.power_stage = on;
  if (on) {
    p_->fault_present = false;
    return;
  }
  p_->fault_present = true;
  p_->homing.homed = p_->prm.encoder == canopen::EncoderKind::Absolute && p_->homing.homed;  // the drive drops its reference
  p_->enter_fault(emcy_code::power_stage);
}
void SimDrive::reboot(can::Nanos now) noexcept {
  p_->now = now;
  p_->reset(false, now);
}
void SimDrive::set_position_error(bool on) noexcept { p_->inj.position_error = on; }
void SimDrive::set_heartbeat(bool on) noexcept { p_->inj.heartbeat = on; }
void SimDrive::set_boots(bool boots) noexcept { p_->inj.boots = boots; }
void SimDrive::set_silent(bool s) noexcept { p_->inj.silent = s; }
void SimDrive::refuse_mode(std::int8_t mode) noexcept { p_->inj.refused_modes |= canopen::supported_mode_bit(mode); }
void SimDrive::set_mode_display_stuck(bool s) noexcept { p_->inj.mode_stuck = s; }
void SimDrive::set_sdo_delay(can::Nanos d) noexcept { p_->inj.sdo_delay = d; }
void SimDrive::inject_sdo_abort(std::uint16_t index, std::uint8_t sub, std::uint32_t code, bool writes_only) noexcept {
  p_->inj.abort_writes_only = writes_only;
  p_->inj.abort_index = index;
  p_->inj.abort_sub = sub;
  p_->inj.abort_code = code;
}
void SimDrive::set_mapping_read_only(bool ro) noexcept { p_->inj.mapping_read_only = ro; }
void SimDrive::force_status_bits(std::uint16_t set, std::uint16_t clear) noexcept {
  p_->inj.force_set = set;
  p_->inj.force_clear = clear;
}
void SimDrive::set_short_tpdo(bool on) noexcept { p_->inj.short_tpdo = on; }
void SimDrive::set_homing_no_switch(bool on) noexcept { p_->inj.homing_no_switch = on; }
void SimDrive::set_homing_no_bit12(bool on) noexcept { p_->inj.homing_no_bit12 = on; }
void SimDrive::set_homing_error_after(double s) noexcept { p_->inj.homing_error_after = s; }
void SimDrive::set_homing_instant(bool on) noexcept { p_->inj.homing_instant = on; }

}  // namespace lindelta::sim
