#include "drive_profile_reader.hpp"

#include <string>

namespace lindelta::config_detail {

namespace {

// The profile's fields, as keys (the names of sim::DriveProfile's members),
// and "profile" for the named base.
#define LINDELTA_PROFILE_KEYS                                                                                 \
  "profile", "boot_time", "sdo_latency", "mode_switch_latency", "refuse_mode_switch_enabled",               \
      "following_error_window", "following_error_time", "following_error_fault", "error_behaviour",           \
      "abort_connection", "sync_loss", "leave_operational", "sync_mismatch_fault", "quick_stop_option",       \
      "halt_option", "fault_reaction_option", "quick_stop_deceleration", "profile_deceleration",              \
      "standstill_velocity", "standstill_time", "holding_brake", "brake_engage_delay"

sim::DriveProfile named(const Map& m, const sim::DriveProfile& fallback) {
  if (!m.has("profile")) return fallback;
  sim::DriveProfile p;
  const std::string name = m.string("profile");
  if (!sim::DriveProfile::named(name, p)) m.fail("profile", "must be strict or lenient (got '" + name + "')");
  return p;
}

// The fields `m` sets, over `p`.
void overrides(const Map& m, sim::DriveProfile& p) {
  p.boot_time = m.number_or("boot_time", non_negative(60), p.boot_time);
  p.sdo_latency = m.number_or("sdo_latency", non_negative(10), p.sdo_latency);
  p.mode_switch_latency = m.number_or("mode_switch_latency", non_negative(10), p.mode_switch_latency);
  p.refuse_mode_switch_enabled = m.boolean_or("refuse_mode_switch_enabled", p.refuse_mode_switch_enabled);
  p.following_error_window =
      static_cast<std::uint32_t>(m.integer_or("following_error_window", 0, 4294967295LL, p.following_error_window));
  p.following_error_time =
      static_cast<std::uint16_t>(m.integer_or("following_error_time", 0, 65535, p.following_error_time));
  p.following_error_fault = m.boolean_or("following_error_fault", p.following_error_fault);
  p.error_behaviour = static_cast<std::uint8_t>(m.integer_or("error_behaviour", 0, 2, p.error_behaviour));
  p.abort_connection = static_cast<std::int16_t>(m.integer_or("abort_connection", 0, 3, p.abort_connection));
  p.sync_loss = m.boolean_or("sync_loss", p.sync_loss);
  p.leave_operational = m.boolean_or("leave_operational", p.leave_operational);
  p.sync_mismatch_fault = m.boolean_or("sync_mismatch_fault", p.sync_mismatch_fault);
  p.quick_stop_option = static_cast<std::int16_t>(m.integer_or("quick_stop_option", 0, 8, p.quick_stop_option));
  p.halt_option = static_cast<std::int16_t>(m.integer_or("halt_option", 1, 4, p.halt_option));
  p.fault_reaction_option =
      static_cast<std::int16_t>(m.integer_or("fault_reaction_option", 0, 4, p.fault_reaction_option));
  p.quick_stop_deceleration = m.number_or("quick_stop_deceleration", positive(1e9), p.quick_stop_deceleration);
  p.profile_deceleration = m.number_or("profile_deceleration", positive(1e9), p.profile_deceleration);
  p.standstill_velocity = m.number_or("standstill_velocity", positive(1e3), p.standstill_velocity);
  p.standstill_time = m.number_or("standstill_time", non_negative(10), p.standstill_time);
  p.holding_brake = m.boolean_or("holding_brake", p.holding_brake);
  p.brake_engage_delay = m.number_or("brake_engage_delay", non_negative(10), p.brake_engage_delay);
}

}  // namespace

void read_drive_profiles(const Map& sim, std::array<sim::DriveProfile, 3>& out) {
  // Axis i: its own named profile, else the common one; the common
  // overrides; then its own.
  const Map all = sim.map("drive", {LINDELTA_PROFILE_KEYS, "axes"});
  const sim::DriveProfile common = named(all, sim::DriveProfile::lenient());
  std::vector<Map> axes;
  if (all.has("axes")) axes = all.maps("axes", 3, {LINDELTA_PROFILE_KEYS});
  for (std::size_t i = 0; i < out.size(); ++i) {
    sim::DriveProfile p = axes.empty() ? common : named(axes[i], common);
    overrides(all, p);
    if (!axes.empty()) overrides(axes[i], p);
    out[i] = p;
  }
}

}  // namespace lindelta::config_detail
