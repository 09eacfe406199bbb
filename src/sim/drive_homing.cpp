// The simulated drive's homing mode (6): the methods of
// canopen/homing_config.hpp run against its rail's sensors (RailSensors),
// stage by stage. A stage moves in one direction at one of 0x6099's speeds
// (ramping at 0x609A) until its event; the last stage's event is the home
// position, latched exactly (a capture input: the edge of a clean switch, or
// the index) or where the first chatter of a bouncing switch was read. The
// position then reads 0x607C there; the drive stops at 0x609A and reports
// bits 12 and 10. A search that runs into a hard stop (torque at its limit,
// not turning) is a homing error (bit 13), except where the method looks for
// the hard stop (-1, -2).
#include <cmath>
#include <numbers>

#include "drive_impl.hpp"

namespace lindelta::sim {

using namespace lindelta::canopen;
using Until = HomingRun::Until;
using Phase = HomingRun::Phase;

namespace {

constexpr double kBlockedTime = 0.02;     // [s] at the torque limit without turning: a hard stop
constexpr double kBlockedTorque = 0.8;    // of the torque limit
constexpr double kTwoPi = 2 * std::numbers::pi;

// The stages of each method (dir +1 toward positive counts; speed 1 or 2).
int stages_of(int method, std::array<HomingRun::Stage, 3>& s) noexcept {
  using S = HomingRun::Stage;
  switch (method) {
    case 17: s = {S{-1, 1, Until::LowOn}, S{+1, 2, Until::LowOff}}; return 2;
    case 18: s = {S{+1, 1, Until::HighOn}, S{-1, 2, Until::HighOff}}; return 2;
    case 19: s = {S{+1, 1, Until::HomeOn}, S{-1, 2, Until::HomeOff}}; return 2;
    case 20: s = {S{+1, 1, Until::HomeOn}, S{-1, 2, Until::HomeOff}, S{+1, 2, Until::HomeOn}}; return 3;
    case 21: s = {S{-1, 1, Until::HomeOn}, S{+1, 2, Until::HomeOff}}; return 2;
    case 22: s = {S{-1, 1, Until::HomeOn}, S{+1, 2, Until::HomeOff}, S{-1, 2, Until::HomeOn}}; return 3;
    case 33: s = {S{-1, 2, Until::Index}}; return 1;
    case 34: s = {S{+1, 2, Until::Index}}; return 1;
    case -1: s = {S{-1, 1, Until::HardStop}, S{+1, 2, Until::Index}}; return 2;
    case -2: s = {S{+1, 1, Until::HardStop}, S{-1, 2, Until::Index}}; return 2;
    default: return 0;  // 35, 37: the current position
  }
}

int switch_of(Until u) noexcept {
  switch (u) {
    case Until::HomeOn: case Until::HomeOff: return 0;
    case Until::LowOn: case Until::LowOff: return 1;
    case Until::HighOn: case Until::HighOff: return 2;
    default: return -1;
  }
}
bool wants_on(Until u) noexcept { return u == Until::HomeOn || u == Until::LowOn || u == Until::HighOn; }

}  // namespace

double SimDrive::Impl::rad_per_s(std::uint16_t index, std::uint8_t sub) const noexcept {
  const detail::Entry* e = index == od::homing_acceleration ? o.homing_accel : sub == 1 ? o.homing_speed1 : o.homing_speed2;
  return e->u32() * motion.rad_per_count();
}

void SimDrive::Impl::encoder_reset() noexcept {
  homing = HomingRun{.homed = prm.encoder == EncoderKind::Absolute && homing.homed, .homed_at = homing.homed_at,
                     .home_angle = homing.home_angle};
  // An incremental encoder starts counting where the motor stands; an absolute
  // one (and the offset a homing gave it: the drive keeps it) reads on.
  if (prm.encoder == EncoderKind::Incremental) enc_offset = -motion.counts();
}

bool SimDrive::Impl::switch_on(int which, double angle) noexcept {
  const RailSensors::Switch& s = which == 0 ? prm.rail.home : which == 1 ? prm.rail.limit_low : prm.rail.limit_high;
  if (!s.present || inj.homing_no_switch) return false;
  if (prm.rail.bounce > 0 && std::fabs(angle - s.edge) < prm.rail.bounce) {
    homing.noise = homing.noise * 1664525u + 1013904223u;
    return (homing.noise >> 16) & 1u;
  }
  return s.active_above ? angle > s.edge : angle < s.edge;
}

void SimDrive::Impl::homing_start() noexcept {
  homing.phase = Phase::Moving;
  homing.completed = false;
  homing.t = 0;
  homing.blocked_for = 0;
  homing.count = inj.homing_instant ? 0 : stages_of(static_cast<std::int8_t>(o.homing_method->u32()), homing.stages);
  homing.stage = 0;
  if (homing.count == 0) return homing_found(motion.angle());
  homing_begin_stage();
}

// Skips a stage (but the last) whose switch already reads as it wants, then
// moves; the readings are taken afresh so only a change from here counts.
void SimDrive::Impl::homing_begin_stage() noexcept {
  const double a = motion.angle();
  while (homing.stage + 1 < homing.count) {
    const HomingRun::Stage& st = homing.stages[static_cast<std::size_t>(homing.stage)];
    const int sw = switch_of(st.until);
    if (sw < 0 || switch_on(sw, a) != wants_on(st.until)) break;
    ++homing.stage;
  }
  const HomingRun::Stage& st = homing.stages[static_cast<std::size_t>(homing.stage)];
  for (int k = 0; k < 3; ++k) homing.prev[static_cast<std::size_t>(k)] = switch_on(k, a);
  homing.prev_angle = a;
  homing.blocked_for = 0;
  const double speed = rad_per_s(od::homing_speeds, static_cast<std::uint8_t>(st.speed));
  motion.start_velocity(st.dir * speed, rad_per_s(od::homing_acceleration, 0));
}

// Whether the stage's event happened between angles `from` and `to`, and where.
bool SimDrive::Impl::homing_event(const HomingRun::Stage& st, double from, double to, double& at) noexcept {
  if (st.until == Until::Index) {
    const double kf = std::floor((from - prm.rail.index_phase) / kTwoPi), kt = std::floor((to - prm.rail.index_phase) / kTwoPi);
    if (kf == kt) return false;
    at = prm.rail.index_phase + kTwoPi * std::max(kf, kt);
    return true;
  }
  if (st.until == Until::HardStop) {
    at = to;
    return homing.blocked_for >= kBlockedTime;
  }
  const int k = switch_of(st.until);
  const bool now = switch_on(k, to), was = homing.prev[static_cast<std::size_t>(k)];
  homing.prev[static_cast<std::size_t>(k)] = now;
  if (now == was || now != wants_on(st.until)) return false;
  const RailSensors::Switch& s = k == 0 ? prm.rail.home : k == 1 ? prm.rail.limit_low : prm.rail.limit_high;
  const bool crossed = (from - s.edge) * (to - s.edge) <= 0;
  at = prm.rail.bounce > 0 || !crossed ? to : s.edge;  // a clean edge is captured where it is
  return true;
}

void SimDrive::Impl::homing_tick(double dt) noexcept {
  if (homing.phase == Phase::Stopping || homing.phase == Phase::Error) {
    if (homing.phase == Phase::Stopping && motion.stopped()) {
      homing.phase = Phase::Done;
      homing.completed = homing.homed = true;
      homing.homed_at = now;
    }
    return;
  }
  if (homing.phase != Phase::Moving) return;
  homing.t += dt;
  if (inj.homing_error_after >= 0 && homing.t >= inj.homing_error_after) return homing_error();
  const HomingRun::Stage& st = homing.stages[static_cast<std::size_t>(homing.stage)];
  // Blocked: pushing the way this stage moves, at the torque limit, not turning
  // (the torque left over from the stage before pushes the other way).
  const double limit = o.max_tq->u32() * rated_torque() / 1000.0;
  const bool blocked = motion.applied() * st.dir >= kBlockedTorque * limit &&
                       std::fabs(motion.velocity()) < 0.1 * rad_per_s(od::homing_speeds, 2) + 1e-3;
  homing.blocked_for = blocked ? homing.blocked_for + dt : 0;
  const double a = motion.angle();
  double at = a;
  const bool event = homing_event(st, homing.prev_angle, a, at);
  homing.prev_angle = a;
  if (event) {
    if (homing.stage + 1 >= homing.count) return homing_found(at);
    ++homing.stage;
    return homing_begin_stage();
  }
  if (homing.blocked_for >= kBlockedTime) homing_error();  // a search ran into the end of the rail
}

void SimDrive::Impl::homing_found(double angle) noexcept {
  // From here on the position reads 0x607C at the home position.
  enc_offset = o.home_off->s32() - angle / motion.rad_per_count();
  homing.home_angle = angle;
  homing.phase = Phase::Stopping;
  motion.start_stop(rad_per_s(od::homing_acceleration, 0));
  if (motion.stopped()) {  // 35 / 37, or a drive that completes where it stands
    homing.phase = Phase::Done;
    homing.completed = homing.homed = true;
    homing.homed_at = now;
  }
}

void SimDrive::Impl::homing_error() noexcept {
  homing.phase = Phase::Error;
  motion.start_stop(rad_per_s(od::homing_acceleration, 0));
}

void SimDrive::Impl::homing_interrupt() noexcept {
  if (homing.phase != Phase::Moving && homing.phase != Phase::Stopping) return;
  if (homing.phase == Phase::Moving) motion.start_stop(rad_per_s(od::homing_acceleration, 0));
  homing.phase = Phase::Idle;  // 0 0 1: interrupted (a reference found before it stays)
}

// CiA 402 homing bits 13, 12, 10: 0 0 0 in progress, 0 0 1 interrupted or not
// started, 0 1 0 attained with the target not reached, 0 1 1 completed, 1 0 x error.
std::uint16_t SimDrive::Impl::homing_bits() const noexcept {
  const std::uint16_t attained = inj.homing_no_bit12 ? 0 : sw::homing_attained;
  switch (homing.phase) {
    case Phase::Moving: return 0;
    case Phase::Stopping: return attained;
    case Phase::Done: return static_cast<std::uint16_t>(sw::target_reached | attained);
    case Phase::Error: return static_cast<std::uint16_t>(sw::homing_error | (motion.stopped() ? sw::target_reached : 0));
    case Phase::Idle: break;
  }
  return static_cast<std::uint16_t>(sw::target_reached | (homing.homed ? attained : 0));
}

}  // namespace lindelta::sim
