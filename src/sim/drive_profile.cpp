#include "lindelta/sim/drive_profile.hpp"

namespace lindelta::sim {

DriveProfile DriveProfile::lenient() noexcept {
  DriveProfile p;
  p.boot_time = 0.02;
  p.sdo_latency = 0;
  p.mode_switch_latency = 0;
  p.refuse_mode_switch_enabled = false;
  p.following_error_fault = false;
  p.error_behaviour = 1;
  p.sync_loss = false;
  p.leave_operational = false;
  p.sync_mismatch_fault = false;
  p.brake_engage_delay = 0;
  return p;
}

bool DriveProfile::named(std::string_view name, DriveProfile& out) noexcept {
  if (name == "strict") out = strict();
  else if (name == "lenient") out = lenient();
  else return false;
  return true;
}

}  // namespace lindelta::sim
