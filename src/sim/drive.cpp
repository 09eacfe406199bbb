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

SimDrive::Impl::Impl(can::Bus& b, const DriveParams& p) : bus(b), prm(p), sdo(p.node), pdo(od), motion(p) {
  build_objects();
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
  power.fault();
  emcy(code, reg);
}

void SimDrive::Impl::controlword(std::uint16_t c) noexcept {
  const Cia402Transition t = power.command(c, o.qs_option->s32() >= 5, fault_present);
  if (t.first == 15) {  // fault reset
    o.err_code->set(0);
    o.err_reg->set(0);
    emcy(0x0000, 0);
  }
  if (t.first == 4 || t.second == 4 || t.first == 16)  // operation enabled: CSP starts at the target
    motion.start_interpolation(static_cast<std::int32_t>(o.target_pos->u32()));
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
  // Braking states end once the motor stands still.
  if (std::fabs(motion.velocity()) < 1e-2) {
    power.reaction_done();
    const std::int32_t qs = o.qs_option->s32();
    if (qs < 5 && qs != 0) power.quick_stop_done();
  }
}

double SimDrive::Impl::torque(double dt) noexcept {
  using K = detail::MotorCommand::Kind;
  detail::MotorCommand c;
  c.limit = o.max_tq->u32() * prm.rated_torque / 1000.0;
  const Cia402State s = power.state();
  if (s == Cia402State::OperationEnabled) {
    if (power.last_controlword() & cw::halt) {
      c.kind = K::Brake;
    } else if (mode() == mode_csp) {
      c.kind = K::Position;
      c.period = period();
      c.torque = static_cast<std::int16_t>(o.tq_off->u32()) * prm.rated_torque / 1000.0;
    } else if (mode() == mode_cst) {
      c.kind = K::Torque;
      c.torque = static_cast<std::int16_t>(o.target_tq->u32()) * prm.rated_torque / 1000.0;
    }
  } else if (s == Cia402State::QuickStopActive || s == Cia402State::FaultReactionActive) {
    c.kind = K::Brake;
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
  for (int i = 0; i < n; ++i) p_->motion.integrate(p_->torque(h), load, h, p_->prm);
}

std::uint8_t SimDrive::node() const noexcept { return p_->prm.node; }
Cia402State SimDrive::state() const noexcept { return p_->power.state(); }
NmtState SimDrive::nmt_state() const noexcept { return p_->nmt.state(); }
std::uint16_t SimDrive::statusword() const noexcept { return p_->statusword(); }
std::int8_t SimDrive::mode() const noexcept { return p_->mode(); }
double SimDrive::angle() const noexcept { return p_->motion.angle(); }
double SimDrive::velocity() const noexcept { return p_->motion.velocity(); }
double SimDrive::applied_torque() const noexcept { return p_->motion.applied(); }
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
