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

namespace {
Nanos seconds(double s) { return Nanos{static_cast<long long>(std::llround(s * 1e9))}; }
}  // namespace

SimDrive::Impl::Impl(can::Bus& b, const DriveParams& p)
    : bus(b),
      prm(p),
      prof(prm.profile),
      sdo(p.node),
      pdo(od),
      motion(p),
      brake(p.profile.holding_brake, p.profile.brake_engage_delay) {
  build_objects();
  brake.hold_now();
}

// ------------------------------------------------------------ sending

void SimDrive::Impl::send(const Frame& f) noexcept {
  if (!inj.silent) bus.send(f);
}

void SimDrive::Impl::respond(const Frame& f) noexcept {
  const Nanos delay = std::max(seconds(prof.sdo_latency), inj.sdo_delay);
  if (delay.count() <= 0) return send(f);
  late.push(f, now + delay);
}

void SimDrive::Impl::send_emcy(const Emcy& e) noexcept {
  const std::uint32_t id = o.emcy_cob->u32();
  if (!nmt.booted() || nmt.stopped() || (id & cob::invalid)) return;
  Frame f = encode_emcy(prm.node, e);
  f.id = id & 0x7FF;
  send(f);
  ++emcy_count;
}

// ------------------------------------------------------------ NMT, frames, SYNC

void SimDrive::Impl::reset(bool communication_only, Nanos t) noexcept {
  od.restore(communication_only);
  if (!communication_only) {
    power.power_on();
    fault_present = !inj.power_stage;
    stage = Stage::Off;
    brake.hold_now();
    Emcy ignored;
    errors.clear_all(ignored);
    errors.clear_history();
    mode_pending = false;
    fe_over = false;
    encoder_reset();  // the application restarts: an incremental count starts again at 0
  }
  store_errors();
  pdo.reset();
  sdo.reset();
  late.clear();
  sync_seen = false;
  sync_off_count = 0;
  nmt.reset(t, seconds(prof.boot_time));
}

void SimDrive::Impl::on_nmt(const Frame& f) noexcept {
  if (f.len < 2 || (f.data[1] != 0 && f.data[1] != prm.node) || !nmt.booted()) return;
  const auto c = static_cast<NmtCommand>(f.data[0]);
  if (nmt.operational() && c != NmtCommand::Start) leaving_operational();
  switch (nmt.command(f, prm.node)) {
    case detail::NmtSlave::Reset::Node: return reset(false, now);
    case detail::NmtSlave::Reset::Communication: return reset(true, now);
    case detail::NmtSlave::Reset::None: break;
  }
  if (!nmt.operational()) sync_seen = false;
}

void SimDrive::Impl::handle(const Frame& f, Nanos t) noexcept {
  now = t;
  if (inj.silent || f.error || f.extended || f.rtr) return;
  if (f.id == cob::nmt) return on_nmt(f);
  if (!nmt.booted()) return;
  const std::uint32_t hc = o.hb_consumer->u32();
  if (hc && f.id == cob::heartbeat + ((hc >> 16) & 0x7F)) return nmt.heard(t);
  if (f.id == (o.sync_cob->u32() & 0x7FF)) return on_sync();
  if (nmt.stopped()) return;
  if (f.id == cob::sdo_rx + prm.node) {
    Frame answer;
    if (sdo.on_request(f, *this, answer)) respond(answer);
    return;
  }
  if (!nmt.operational()) return;
  if (const int k = pdo.rpdo_of(f.id); k >= 0) {
    if (pdo.receive(k, f, *this)) {
      ++rpdo_count;
      Emcy e;
      if (errors.clear(emcy_code::pdo_length, e)) {
        store_errors();
        send_emcy(e);
      }
    } else if (!errors.active(emcy_code::pdo_length)) {
      raise_error(emcy_code::pdo_length);  // PDO not processed due to length error
    }
  }
}

void SimDrive::Impl::on_sync() noexcept {
  if (!nmt.operational()) return;
  check_sync_period();
  SyncRecord& r = sync_rec;
  ++r.count;
  // Latch the RPDOs that arrived in the last period, then sample and send.
  const double T = period();
  r.rpdo_fresh = pdo.latch(*this);
  motion.sync(static_cast<std::int32_t>(o.target_pos->u32()) - enc_offset, power.state() == Cia402State::OperationEnabled, T);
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
  if (mode_pending && t >= mode_due) {
    mode_pending = false;
    if (!inj.mode_stuck) o.mode_disp->set(static_cast<std::uint8_t>(pending_mode));
  }
  supervise(t);
  late.release(t, [this](const Frame& f) { send(f); });
  // A fault reaction ends, and a quick stop with option 1-4 ends, at standstill.
  const Cia402State s = power.state();
  if ((s == Cia402State::FaultReactionActive || (s == Cia402State::QuickStopActive && o.qs_option->s32() < 5)) &&
      motion.stopped()) {
    power.reaction_done();
    power.quick_stop_done();
    after_transition(s);
  }
  if (nmt.operational()) {
    refresh();
    std::array<Frame, 4> tx;
    const std::size_t n = pdo.event_tpdos(t, tx);
    for (std::size_t i = 0; i < n && i < tx.size(); ++i) send(tx[i]);
  }
}

// ------------------------------------------------------------ SimDrive

SimDrive::SimDrive(can::Bus& bus, const DriveParams& p) {
  if (p.node < 1 || p.node > 127) throw std::invalid_argument("sim drive: node id must be 1..127");
  if (!(p.counts_per_rev > 0) || !(p.rated_torque > 0) || !(p.inertia > 0) || !(p.max_torque > 0))
    throw std::invalid_argument("sim drive: counts_per_rev, rated_torque, max_torque and inertia must be > 0");
  const DriveProfile& q = p.profile;
  if (!(q.boot_time >= 0) || !(q.sdo_latency >= 0) || !(q.mode_switch_latency >= 0) || !(q.brake_engage_delay >= 0) ||
      !(q.quick_stop_deceleration > 0) || !(q.profile_deceleration > 0) || !(q.standstill_velocity > 0) ||
      !(q.standstill_time >= 0))
    throw std::invalid_argument("sim drive: profile times must be >= 0, decelerations and standstill velocity > 0");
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
  const RailSensors& rail = p_->prm.rail;
  for (int i = 0; i < n; ++i) {
    const double tau = p_->torque(h);
    p_->motion.integrate(tau, load, h, p_->brake.holding(), p_->prm);
    if (rail.hard_low < rail.hard_high) p_->motion.clamp_angle(rail.hard_low, rail.hard_high);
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
std::int32_t SimDrive::position_counts() const noexcept { return AxisScaling::saturate(p_->reported_counts()); }
bool SimDrive::homed() const noexcept { return p_->homing.homed; }
can::Nanos SimDrive::homed_at() const noexcept { return p_->homing.homed_at; }
double SimDrive::home_angle() const noexcept { return p_->homing.home_angle; }
const SyncRecord& SimDrive::last_sync() const noexcept { return p_->sync_rec; }
std::uint32_t SimDrive::emcy_sent() const noexcept { return p_->emcy_count; }
std::uint32_t SimDrive::rpdos() const noexcept { return p_->rpdo_count; }
const DriveParams& SimDrive::params() const noexcept { return p_->prm; }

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
