#include "lindelta/sim/drive.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "drive_impl.hpp"
#include "lindelta/canopen/emcy.hpp"
#include "lindelta/canopen/units.hpp"

namespace lindelta::sim {

using namespace lindelta::canopen;
using can::Frame;
using can::Nanos;

SimDrive::Impl::Impl(can::Bus& b, const DriveParams& p)
    : bus(b), prm(p), sdo(p.node), pdo(od), motion(p), brake(p.holding_brake, p.brake_engage_delay) {
  build_objects();
  brake.hold_now();
}

// ------------------------------------------------------------ sending

void SimDrive::Impl::send(const Frame& f) noexcept {
  if (!inj.silent) bus.send(f);
}

void SimDrive::Impl::respond(const Frame& f) noexcept {
  if (inj.sdo_delay.count() <= 0) return send(f);
  late.push(f, now + inj.sdo_delay);
}

void SimDrive::Impl::emcy(std::uint16_t code, std::uint8_t reg) noexcept {
  if (!nmt.booted() || nmt.stopped()) return;
  Emcy e;
  e.code = code;
  e.register_ = reg;
  send(encode_emcy(prm.node, e));
  ++emcy_count;
}

// ------------------------------------------------------------ CiA 402

void SimDrive::Impl::enter_fault(std::uint16_t code) noexcept {
  std::uint8_t reg = 0x01;
  switch (code >> 12) {
    case 0x2: reg |= 0x02; break;
    case 0x3: reg |= 0x04; break;
    case 0x4: reg |= 0x08; break;
    case 0x8: reg |= (code >> 8) == 0x81 || (code >> 8) == 0x82 ? 0x10 : 0x00; break;
    default: break;
  }
  o.err_code->set(code);
  o.err_reg->set(reg);
  const Cia402State from = power.state();
  power.fault();
  after_transition(from);
  emcy(code, reg);
}

void SimDrive::Impl::controlword(std::uint16_t c) noexcept {
  const Cia402State from = power.state();
  const Cia402Transition t = power.command(c, o.qs_option->s32() >= 5, fault_present);
  if (t.first == 15) {  // fault reset
    o.err_code->set(0);
    o.err_reg->set(0);
    emcy(0x0000, 0);
  }
  after_transition(from);
  // Halt (bit 8) in Operation enabled: stop by the halt option; cleared: follow the target again.
  const bool halt = (c & cw::halt) != 0;
  if (power.state() == Cia402State::OperationEnabled && halt != halted) {
    halted = halt;
    if (halt) motion.start_stop(deceleration(o.halt_option->s32()));
    else motion.start_interpolation(static_cast<std::int32_t>(o.target_pos->u32()));
  }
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
  const bool at_rest = std::fabs(motion.velocity()) < prm.standstill_velocity;
  if (stage == Stage::On && at_rest && brake.present()) {
    if (!motion.stopping()) motion.start_stop(0);  // hold here (a stop that ended holds already)
    stage = Stage::HoldForBrake;
  } else if (stage != Stage::HoldForBrake) {
    stage = Stage::Off;
  }
  brake.engage();
  if (brake.holding()) stage = Stage::Off;
}

void SimDrive::Impl::after_transition(Cia402State from) noexcept {
  using S = Cia402State;
  const S to = power.state();
  if (to == from) return;
  switch (to) {
    case S::OperationEnabled:
      stage = Stage::On;
      brake.release();
      halted = false;
      motion.start_interpolation(static_cast<std::int32_t>(o.target_pos->u32()));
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
      if (stage != Stage::On || option == 0) {  // nothing to stop, or coast
        power.reaction_done();
        if (stage == Stage::On) stage = Stage::Off;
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
  std::uint16_t s = power.statusword(true);
  if (power.state() == Cia402State::OperationEnabled && (mode() == mode_csp || mode() == mode_cst)) {
    s |= sw::following;
    if (mode() == mode_csp && std::fabs(motion.target_counts() - motion.counts()) > o.fe_window->u32())
      s |= sw::following_error;
  }
  return static_cast<std::uint16_t>((s | inj.force_set) & ~inj.force_clear);
}

// ------------------------------------------------------------ NMT, frames, SYNC

void SimDrive::Impl::reset(bool communication_only, Nanos t) noexcept {
  od.restore(communication_only);
  if (!communication_only) {
    power.power_on();
    fault_present = false;
    stage = Stage::Off;
    brake.hold_now();
  }
  pdo.reset();
  sdo.reset();
  late.clear();
  nmt.reset(t, prm.boot_delay);
}

void SimDrive::Impl::handle(const Frame& f, Nanos t) noexcept {
  now = t;
  if (inj.silent || f.error || f.extended || f.rtr) return;
  if (f.id == cob::nmt) {
    switch (nmt.command(f, prm.node)) {
      case detail::NmtSlave::Reset::Node: return reset(false, now);
      case detail::NmtSlave::Reset::Communication: return reset(true, now);
      case detail::NmtSlave::Reset::None: return;
    }
  }
  if (!nmt.booted()) return;
  const std::uint32_t hc = o.hb_consumer->u32();
  if (hc && f.id == cob::heartbeat + ((hc >> 16) & 0x7F)) return nmt.heard(t);
  if (f.id == cob::sync) return on_sync();
  if (nmt.stopped()) return;
  if (f.id == cob::sdo_rx + prm.node) {
    Frame answer;
    if (sdo.on_request(f, *this, answer)) respond(answer);
    return;
  }
  if (!nmt.operational()) return;
  if (const int k = pdo.rpdo_of(f.id); k >= 0) {
    if (pdo.receive(k, f, *this)) ++rpdo_count;
    else emcy(0x8210, 0x10);  // PDO not processed due to length error
  }
}

void SimDrive::Impl::on_sync() noexcept {
  if (!nmt.operational()) return;
  SyncRecord& r = sync_rec;
  ++r.count;
  // Latch the RPDOs that arrived in the last period, then sample and send.
  const double T = period();
  r.rpdo_fresh = pdo.latch(*this);
  motion.sync(static_cast<std::int32_t>(o.target_pos->u32()), power.state() == Cia402State::OperationEnabled, T);
  r.controlword = static_cast<std::uint16_t>(o.cw->u32());
  r.target_position = static_cast<std::int32_t>(o.target_pos->u32());
  r.torque_offset = static_cast<std::int16_t>(o.tq_off->u32());
  r.target_torque = static_cast<std::int16_t>(o.target_tq->u32());
  refresh();
  r.statusword = static_cast<std::uint16_t>(o.sw->u32());
  r.position = static_cast<std::int32_t>(o.pos->u32());
  r.torque = static_cast<std::int16_t>(o.tq->u32());
  std::array<Frame, 4> tx;
  const std::size_t n = pdo.due_tpdos(tx);
  for (std::size_t i = 0; i < n && i < tx.size(); ++i) {
    if (inj.short_tpdo && tx[i].len > 0) tx[i].len = static_cast<std::uint8_t>(tx[i].len - 1);
    send(tx[i]);
  }
  r.tpdo_sent = n > 0;
}

void SimDrive::Impl::tick(Nanos t) noexcept {
  now = t;
  if (nmt.boot_due(t) && inj.boots) {
    nmt.boot(t, o.hb_time->u32());
    power.initialised();
    send(can::make_frame(cob::heartbeat + prm.node, 1, {0x00}));
  }
  if (inj.heartbeat && nmt.heartbeat_due(t, o.hb_time->u32()))
    send(can::make_frame(cob::heartbeat + prm.node, 1, {static_cast<std::uint8_t>(nmt.state())}));
  // Heartbeat consumer 0x1016: the master went silent -> EMCY 0x8130 and a fault.
  if (nmt.consumer_timed_out(t, o.hb_consumer->u32())) {
    fault_present = false;
    enter_fault(0x8130);
  }
  late.release(t, [this](const Frame& f) { send(f); });
  // A fault reaction ends, and a quick stop with option 1-4 ends, at standstill.
  const Cia402State s = power.state();
  if ((s == Cia402State::FaultReactionActive || (s == Cia402State::QuickStopActive && o.qs_option->s32() < 5)) &&
      motion.stopped()) {
    power.reaction_done();
    power.quick_stop_done();
    after_transition(s);
  }
}

double SimDrive::Impl::torque(double dt) noexcept {
  using K = detail::MotorCommand::Kind;
  brake.advance(dt);
  if (stage == Stage::HoldForBrake && brake.holding()) stage = Stage::Off;
  detail::MotorCommand c;
  c.limit = o.max_tq->u32() * prm.rated_torque / 1000.0;
  const Cia402State s = power.state();
  if (stage == Stage::HoldForBrake) {
    c.kind = K::Stop;
  } else if (stage == Stage::Off) {
    c.kind = K::Off;
  } else if (s == Cia402State::OperationEnabled) {
    if (halted) {
      c.kind = K::Stop;
    } else if (mode() == mode_csp) {
      c.kind = K::Position;
      c.period = period();
      c.torque = static_cast<std::int16_t>(o.tq_off->u32()) * prm.rated_torque / 1000.0;
    } else if (mode() == mode_cst) {
      c.kind = K::Torque;
      c.torque = static_cast<std::int16_t>(o.target_tq->u32()) * prm.rated_torque / 1000.0;
    }
  } else if (s == Cia402State::QuickStopActive || s == Cia402State::FaultReactionActive) {
    c.kind = K::Stop;
  }
  return motion.torque(dt, c);
}

// ------------------------------------------------------------ SimDrive

SimDrive::SimDrive(can::Bus& bus, const DriveParams& p) {
  if (p.node < 1 || p.node > 127) throw std::invalid_argument("sim drive: node id must be 1..127");
  if (!(p.counts_per_rev > 0) || !(p.rated_torque > 0) || !(p.inertia > 0) || !(p.max_torque > 0))
    throw std::invalid_argument("sim drive: counts_per_rev, rated_torque, max_torque and inertia must be > 0");
  p_ = std::make_unique<Impl>(bus, p);
}
SimDrive::~SimDrive() = default;

void SimDrive::power_on(Nanos now) noexcept {
  p_->now = now;
  p_->reset(false, now);
}
void SimDrive::process(Nanos now) noexcept {
  Frame f;
  for (int i = 0; i < 4096 && p_->bus.poll(f) == can::RecvStatus::Ok; ++i) p_->handle(f, now);
  p_->tick(now);
}
void SimDrive::handle(const Frame& f, Nanos now) noexcept { p_->handle(f, now); }
void SimDrive::tick(Nanos now) noexcept { p_->tick(now); }

double SimDrive::torque(double dt) noexcept { return p_->torque(dt); }
void SimDrive::set_feedback(double angle, double velocity, double measured) noexcept {
  p_->motion.set_feedback(angle, velocity, measured);
}
void SimDrive::step_motor(double dt, double load) noexcept {
  if (!(dt > 0)) return;
  const int n = std::max(1, static_cast<int>(std::ceil(dt / 50e-6)));
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    const double tau = p_->torque(h);
    p_->motion.integrate(tau, load, h, p_->brake.holding(), p_->prm);
  }
}

std::uint8_t SimDrive::node() const noexcept { return p_->prm.node; }
Cia402State SimDrive::state() const noexcept { return p_->power.state(); }
NmtState SimDrive::nmt_state() const noexcept { return p_->nmt.state(); }
std::uint16_t SimDrive::statusword() const noexcept { return p_->statusword(); }
std::int8_t SimDrive::mode() const noexcept { return p_->mode(); }
double SimDrive::angle() const noexcept { return p_->motion.angle(); }
double SimDrive::velocity() const noexcept { return p_->motion.velocity(); }
double SimDrive::applied_torque() const noexcept { return p_->motion.applied(); }
bool SimDrive::brake_engaged() const noexcept { return p_->brake.holding(); }
std::int32_t SimDrive::position_counts() const noexcept { return AxisScaling::saturate(p_->motion.counts()); }
const SyncRecord& SimDrive::last_sync() const noexcept { return p_->sync_rec; }
std::uint32_t SimDrive::emcy_sent() const noexcept { return p_->emcy_count; }
std::uint32_t SimDrive::rpdos() const noexcept { return p_->rpdo_count; }

std::uint32_t SimDrive::read(std::uint16_t index, std::uint8_t sub, std::uint32_t& value) noexcept {
  const detail::Entry* e = nullptr;
  const std::uint32_t r = p_->read_object(index, sub, e);
  if (!r) value = e->u32();
  return r;
}
std::uint32_t SimDrive::write(std::uint16_t index, std::uint8_t sub, std::uint32_t value) noexcept {
  const detail::Entry* e = p_->od.find(index, sub);
  std::uint8_t b[4];
  put_le(b, value, 4);
  return p_->write_object(index, sub, b, e && e->size ? e->size : 4);
}

}  // namespace lindelta::sim
