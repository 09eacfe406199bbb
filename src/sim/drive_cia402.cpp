// What the simulated drive's CiA 402 state changes do: errors and faults, the
// controlword, the power stage and brake on each transition, the statusword
// it shows, and the torque command of each state.
#include <cmath>

#include "drive_impl.hpp"

namespace lindelta::sim {

using namespace lindelta::canopen;
using K = detail::MotorCommand::Kind;

void SimDrive::Impl::raise_error(std::uint16_t code) noexcept {
  const Emcy e = errors.raise(code);
  store_errors();
  send_emcy(e);
}

void SimDrive::Impl::enter_fault(std::uint16_t code) noexcept {
  o.err_code->set(code);
  raise_error(code);
  const Cia402State from = power.state();
  power.fault();
  after_transition(from);
}

void SimDrive::Impl::controlword(std::uint16_t c) noexcept {
  const Cia402State from = power.state();
  const std::uint16_t before = power.last_controlword();
  const Cia402Transition t = power.command(c, o.qs_option->s32() >= 5, fault_present);
  if (t.first == 15) {  // fault reset: every error is gone
    o.err_code->set(0);
    Emcy e;
    if (errors.clear_all(e)) {
      store_errors();
      send_emcy(e);
    }
  }
  after_transition(from);
  // Halt (bit 8) in Operation enabled: stop by the halt option; cleared: follow the target again.
  const bool halt = (c & cw::halt) != 0;
  if (power.state() == Cia402State::OperationEnabled && halt != halted) {
    halted = halt;
    if (halt) {
      homing_interrupt();
      motion.start_stop(deceleration(o.halt_option->s32()));
    } else if (mode() == mode_homing) {
      motion.start_stop(0);  // hold: homing starts on bit 4
    } else {
      motion.start_interpolation(static_cast<std::int32_t>(o.target_pos->u32()) - enc_offset);
    }
  }
  // Homing mode: bit 4's rising edge in Operation enabled starts the homing, its falling edge interrupts it.
  if (power.state() == Cia402State::OperationEnabled && mode() == mode_homing && !halted) {
    const bool start = c & cw::homing_start, was = before & cw::homing_start;
    if (start && !was) homing_start();
    else if (!start && was) homing_interrupt();
  }
}

void SimDrive::Impl::command(Cia402Command c) noexcept {
  const Cia402State from = power.state();
  power.internal(c);
  after_transition(from);
}

double SimDrive::Impl::deceleration(std::int32_t ramp) const noexcept {
  const double per_count = motion.rad_per_count();
  if (ramp == 1) return o.profile_decel->u32() * per_count;
  if (ramp == 2) return o.qs_decel->u32() * per_count;
  return 0;  // 3, 4: at the torque (current, voltage) limit
}

void SimDrive::Impl::power_off() noexcept {
  // At standstill the drive holds the motor until the brake holds it;
  // otherwise it lets go at once and the brake closes on a turning motor.
  const bool at_rest = std::fabs(motion.velocity()) < prof.standstill_velocity;
  if (stage == Stage::On && at_rest && brake.present() && inj.power_stage) {
    if (!motion.stopping()) motion.start_stop(0);  // hold here (a stop that ended holds already)
    stage = Stage::HoldForBrake;
  } else if (stage != Stage::HoldForBrake || !inj.power_stage) {
    stage = Stage::Off;
  }
  brake.engage();
  if (brake.holding()) stage = Stage::Off;
}

void SimDrive::Impl::after_transition(Cia402State from) noexcept {
  using S = Cia402State;
  const S to = power.state();
  if (to == from) return;
  if (from == S::OperationEnabled) homing_interrupt();
  switch (to) {
    case S::OperationEnabled:
      stage = Stage::On;
      brake.release();
      halted = false;
      fe_over = false;
      if (mode() == mode_homing) motion.start_stop(0);  // holding until bit 4 rises
      else motion.start_interpolation(static_cast<std::int32_t>(o.target_pos->u32()) - enc_offset);
      return;
    case S::QuickStopActive: {
      const std::int32_t option = o.qs_option->s32();
      if (option == 0) {  // disable drive function: let the motor go
        power.quick_stop_done();
        stage = Stage::Off;
        brake.engage();
        return;
      }
      motion.start_stop(deceleration(option > 4 ? option - 4 : option));
      return;
    }
    case S::FaultReactionActive: {
      const std::int32_t option = o.fault_option->s32();
      if (stage != Stage::On || option == 0 || !inj.power_stage) {  // nothing to stop with, or coast
        power.reaction_done();
        if (stage == Stage::On || !inj.power_stage) stage = Stage::Off;
        brake.engage();
        return;
      }
      motion.start_stop(deceleration(option));
      return;
    }
    default:  // switch on disabled, ready to switch on, switched on, fault: no torque
      if (from == S::OperationEnabled || from == S::QuickStopActive || from == S::FaultReactionActive) power_off();
      return;
  }
}

std::uint16_t SimDrive::Impl::statusword() const noexcept {
  const bool warning = errors.error_register() != 0 && power.state() != Cia402State::Fault &&
                       power.state() != Cia402State::FaultReactionActive;
  std::uint16_t s = power.statusword(inj.power_stage, warning);
  if (mode() == mode_homing) s |= homing_bits();
  if (power.state() == Cia402State::OperationEnabled && (mode() == mode_csp || mode() == mode_cst)) {
    s |= sw::following;
    if (mode() == mode_csp && following_error() > o.fe_window->u32()) s |= sw::following_error;
  }
  return static_cast<std::uint16_t>((s | inj.force_set) & ~inj.force_clear);
}

double SimDrive::Impl::following_error() const noexcept {
  const double e = std::fabs(motion.demand_counts() - motion.counts());  // the interpolated demand
  return inj.position_error ? e + 2.0 * o.fe_window->u32() + 1.0 : e;
}

double SimDrive::Impl::torque(double dt) noexcept {
  brake.advance(dt);
  if (stage == Stage::HoldForBrake && brake.holding()) stage = Stage::Off;
  detail::MotorCommand c;
  c.limit = o.max_tq->u32() * rated_torque() / 1000.0;
  const Cia402State s = power.state();
  if (stage == Stage::HoldForBrake) {
    c.kind = K::Stop;
  } else if (stage == Stage::Off) {
    c.kind = K::Off;
  } else if (s == Cia402State::OperationEnabled) {
    if (halted) {
      c.kind = K::Stop;
    } else if (mode() == mode_homing) {
      homing_tick(dt);
      c.kind = homing.phase == HomingRun::Phase::Moving ? K::Velocity : K::Stop;
    } else if (mode() == mode_csp) {
      c.kind = K::Position;
      c.period = period();
      c.torque = static_cast<std::int16_t>(o.tq_off->u32()) * rated_torque() / 1000.0;
    } else if (mode() == mode_cst) {
      c.kind = K::Torque;
      c.torque = static_cast<std::int16_t>(o.target_tq->u32()) * rated_torque() / 1000.0;
    }
  } else if (s == Cia402State::QuickStopActive || s == Cia402State::FaultReactionActive) {
    c.kind = K::Stop;
  }
  return motion.torque(dt, c);
}

}  // namespace lindelta::sim
