#include "lindelta/cell/cycle.hpp"

#include <cmath>
#include <chrono>
#include <cstdio>

#include "lindelta/model/kinematics.hpp"
#include "lindelta/rt/periodic.hpp"
#include "lindelta/rt/realtime.hpp"

namespace lindelta::cell {

using controller::Cause;
using controller::Event;
using controller::LifecycleState;

namespace {
constexpr std::size_t kCommands = 256, kEvents = 1024, kSnapshots = 2048, kRows = 1u << 15;
constexpr int kRealtimePriority = 80;
constexpr std::int64_t kSettleWait_ns = 2'000'000'000;  // enable waits this long for feedback to settle
}  // namespace

Cycle::Cycle(controller::Controller& ctl, can::Bus& bus, sim::Rig* rig, CellTarget& target, const CycleOptions& options)
    : ctl_(ctl), bus_(bus), rig_(rig), target_(target), opt_(options), commands_(kCommands), events_(kEvents),
      snapshots_(kSnapshots), rows_(kRows) {}

Cycle::~Cycle() { stop(); }

void Cycle::start() {
  running_.store(true, std::memory_order_release);
  thread_ = std::thread([this] {
    if (opt_.realtime) static_cast<void>(rt::make_thread_realtime(kRealtimePriority));
    loop();
  });
}

void Cycle::stop() {
  quit_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

void Cycle::loop() noexcept {
  rt::PeriodicClock clock(static_cast<std::int64_t>(ctl_.period() * 1e9 + 0.5));
  clock.start(rt::monotonic_ns() + clock.period());
  while (!quit_.load(std::memory_order_acquire)) {
    const std::int64_t latency = opt_.pace ? clock.wait() : 0;
    one(latency);
    if (opt_.pace) latency_.add(latency);
    overruns_.store(clock.overruns(), std::memory_order_relaxed);
  }
  running_.store(false, std::memory_order_release);
}

Vec3 Cycle::measured_pose(bool& ok) noexcept {
  ok = forward_kinematics(ctl_.robot(), fk_, ctl_.measured_position()) == Status::Ok;
  return ok ? fk_.P : target_.rest();
}

// Commands from the cell thread, all of them before the cycle: the target's
// own (override, stop, jog) at once, the lifecycle's as requests that
// requests() walks through over the next cycles.
void Cycle::apply(const Command& c) noexcept {
  switch (c.kind) {
    case CommandKind::Enable: enable_req_ = true, enable_deadline_ns_ = rt::monotonic_ns() + kSettleWait_ns; break;
    case CommandKind::Disable:
      disable_req_ = true;
      epoch_ = std::max(epoch_, c.epoch);
      target_.stop(epoch_);
      break;
    case CommandKind::Stop:
      epoch_ = std::max(epoch_, c.epoch);
      target_.stop(epoch_);
      break;
    case CommandKind::Reset: reset_req_ = true; break;
    case CommandKind::Home: home_req_ = true; break;
    case CommandKind::Override: target_.set_override(c.value); break;
    case CommandKind::Jog:
      if (state_ == GroupState::Standby || state_ == GroupState::Moving) target_.jog(c.velocity, c.until_ns);
      break;
    case CommandKind::JogStop: target_.end_jog(); break;
    case CommandKind::QuickStop: ctl_.stop(c.epoch ? static_cast<int>(c.epoch) : -1); break;
  }
}

// The lifecycle's side of enable, disable and reset.
void Cycle::requests() noexcept {
  const LifecycleState lc = ctl_.state();
  if (enable_req_ && !faulted_) {
    if (lc == LifecycleState::Configured && ctl_.lifecycle().settled()) {
      bool ok = false;
      const Vec3 here = measured_pose(ok);
      target_.clear(Outcome::Cancelled, here, epoch_);
      ctl_.follow(&target_);
      enable_req_ = !ctl_.enable();
      following_ = true;
    } else if (lc != LifecycleState::Configured || rt::monotonic_ns() > enable_deadline_ns_) {
      enable_req_ = false;  // already enabled, or never settled (the cell's reply times out)
    }
  }
  if (home_req_) {  // disabled and settled: the controller's homing (its refusal ends the request too)
    if (!faulted_ && lc == LifecycleState::Configured && ctl_.lifecycle().settled()) static_cast<void>(ctl_.home());
    if (faulted_ || lc != LifecycleState::Configured || ctl_.lifecycle().settled()) home_req_ = false;
  }
  if (disable_req_ && lc == LifecycleState::Moving && target_.idle()) ctl_.disable();
  if (lc == LifecycleState::Released || (lc == LifecycleState::Aborted && !faulted_)) {
    if (!faulted_) ctl_.reset();  // a clean end: re-armed at once (disabled)
  }
  if (reset_req_) {
    if (!faulted_) reset_req_ = false;
    else if (ctl_.lifecycle().finished()) ctl_.reset();
  }
  const double wanted = target_.running() ? target_.part_payload() : opt_.base_payload;
  if (wanted != payload_ && ctl_.set_payload(wanted)) payload_ = wanted;
}

void Cycle::one(std::int64_t latency_ns) noexcept {
  const std::int64_t now_ns = rt::monotonic_ns();
  now_s_ = static_cast<double>(now_ns) * 1e-9;
  target_.set_clock(now_s_, now_ns);
  Command c;
  while (commands_.try_pop(c)) apply(c);
  if (logger_failed_.load(std::memory_order_acquire) && !logger_seen_) {
    logger_seen_ = true;
    ctl_.fault(Event{Cause::Logger, 0, "run.csv not written (the record writer failed)"});
  }
  requests();
  const can::Nanos now = rig_ ? rig_->now() : bus_.now();
  ctl_.read(now);
  bool ok = false;
  const Vec3 here = measured_pose(ok);
  target_.set_measured(here, ok);
  ctl_.update(now);
  ctl_.write(now);
  after_update();
  publish(latency_ns);
  if (rig_) {
    if (opt_.sim_hook) opt_.sim_hook(*rig_);
    const Status ps = rig_->advance(ctl_.period());
    if (ps != Status::Ok && !plant_failed_) {
      plant_failed_ = true;
      ctl_.fault(Event{Cause::Plant, 0, "simulated robot failed"});
    }
  }
  cycles_.fetch_add(1, std::memory_order_relaxed);
  // Unpaced (simulated time, cycles back to back) is faster than any writer:
  // wait for it rather than lose rows. A paced cycle never waits (a full ring drops and counts).
  if (!opt_.pace)
    while (rows_pushed_ - rows_taken_.load(std::memory_order_acquire) > kRows / 2 && !quit_.load(std::memory_order_relaxed))
      std::this_thread::sleep_for(std::chrono::microseconds(200));
  if (opt_.probe) probed_.store(opt_.probe(), std::memory_order_relaxed);
}

}  // namespace lindelta::cell
