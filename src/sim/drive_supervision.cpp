// The simulated drive watching its surroundings, as a servo does: the
// master's heartbeat (0x1016), the SYNC (its loss, and a period that
// disagrees with 0x60C2), the following error (0x6065 / 0x6066), leaving
// Operational; each a communication error handled by 0x6007 (abort
// connection option) and 0x1029 (NMT error behaviour), or a fault.
#include <cmath>

#include "drive_impl.hpp"

namespace lindelta::sim {

using namespace lindelta::canopen;
using can::Nanos;

void SimDrive::Impl::communication_error(std::uint16_t code, bool nmt_behaviour) noexcept {
  const bool driving = stage == Stage::On;
  switch (o.abort_connection->s32()) {
    case 1:
      fault_present = false;
      enter_fault(code);
      break;
    case 2:
      raise_error(code);
      if (driving) command(Cia402Command::DisableVoltage);
      break;
    case 3:
      raise_error(code);
      if (driving) command(Cia402Command::QuickStop);
      break;
    default:
      raise_error(code);
      break;
  }
  if (!nmt_behaviour) return;
  switch (o.error_behaviour->u32()) {
    case 0:
      if (nmt.operational()) nmt.enter(NmtState::PreOperational);
      break;
    case 2: nmt.enter(NmtState::Stopped); break;
    default: break;
  }
  if (!nmt.operational()) sync_seen = false;
}

void SimDrive::Impl::leaving_operational() noexcept {
  if (prof.leave_operational && stage == Stage::On) communication_error(emcy_code::communication, false);
  sync_seen = false;
}

void SimDrive::Impl::supervise(Nanos t) noexcept {
  // Heartbeat consumer 0x1016: the master went silent.
  if (nmt.consumer_timed_out(t, o.hb_consumer->u32())) communication_error(emcy_code::heartbeat, true);
  // SYNC loss: none for three expected periods (0x1006, else 0x60C2) while operational.
  if (prof.sync_loss && sync_seen && nmt.operational()) {
    const std::uint32_t us = o.cycle_period->u32();
    const double expected = us ? us * 1e-6 : period();
    if ((t - last_sync).count() * 1e-9 > 3 * expected) {
      sync_seen = false;
      communication_error(emcy_code::sync_lost, true);
    }
  }
  // Following error: beyond 0x6065 for longer than 0x6066, in CSP while driving the motor.
  const bool driving_csp = stage == Stage::On && power.state() == Cia402State::OperationEnabled && !halted &&
                           mode() == mode_csp;
  const bool over = driving_csp && following_error() > o.fe_window->u32();
  if (!over) {
    fe_over = false;
  } else if (!fe_over) {
    fe_over = true;
    fe_since = t;
  } else if (prof.following_error_fault && t - fe_since >= std::chrono::milliseconds(o.fe_time->u32())) {
    fe_over = false;
    fault_present = false;
    enter_fault(emcy_code::following_error);
  }
}

void SimDrive::Impl::check_sync_period() noexcept {
  const Nanos t = now;
  if (sync_seen && prof.sync_mismatch_fault && stage == Stage::On &&
      power.state() == Cia402State::OperationEnabled && (mode() == mode_csp || mode() == mode_cst)) {
    const double seen = (t - last_sync).count() * 1e-9, T = period();
    sync_off_count = std::fabs(seen - T) > 0.1 * T ? sync_off_count + 1 : 0;
    if (sync_off_count >= 5) {
      sync_off_count = 0;
      fault_present = false;
      enter_fault(emcy_code::sync_parameter);
    }
  } else {
    sync_off_count = 0;
  }
  sync_seen = true;
  last_sync = t;
}

}  // namespace lindelta::sim
