// Bring-up: NMT reset, boot-up, each drive configured (drive_setup.cpp), NMT
// start confirmed by heartbeat; and back to pre-operational.
#include <fmt/format.h>

#include <algorithm>

#include "drive_setup.hpp"
#include "lindelta/canopen/master.hpp"
#include "seconds.hpp"

namespace lindelta::canopen {

namespace {

[[noreturn]] void bus_failed(const can::Bus& bus, const char* what) {
  throw BringUpError(BringUpFailure::BusFailure, 0, 0, 0, 0,
                     fmt::format("CANopen {}: {}: the bus refused the frame or failed", bus.name(), what));
}

}  // namespace

bool Master::all_booted() const {
  return std::all_of(drives_.begin(), drives_.end(), [](const DriveProxy& d) { return d.booted_; });
}
bool Master::all_operational() const {
  return std::all_of(drives_.begin(), drives_.end(), [](const DriveProxy& d) { return d.nmt_ == NmtState::Operational; });
}

void Master::reset_nodes() {
  for (auto& d : drives_) {
    d.booted_ = false;
    d.nmt_ = NmtState::Unknown;
    if (!send_nmt(NmtCommand::ResetNode, d.node_)) bus_failed(bus_, "NMT reset node");
  }
  if (wait_until(bus_.now() + detail::seconds(cfg_.bus.boot_timeout), &Master::all_booted) == Wait::BusFailed)
    bus_failed(bus_, "waiting for boot-up");
  std::string missing;
  int first = 0;
  for (auto& d : drives_)
    if (!d.booted_) {
      missing += (missing.empty() ? "" : ", ") + std::to_string(d.node_);
      if (!first) first = d.node_;
    }
  if (!missing.empty())
    throw BringUpError(BringUpFailure::NoBootUp, first, 0, 0, 0,
                       fmt::format("node {}: no boot-up message within {:.1f} s after NMT reset node (is the drive "
                                   "powered and on {}, with the right node id and bit rate?)",
                                   missing, cfg_.bus.boot_timeout, bus_.name()));
}

void Master::configure_with_retries(DriveProxy& d) {
  // A node can send a boot-up after we already saw one (its power-on boot-up crossing
  // our reset on the bus): then it lost what we wrote, so configure it again.
  constexpr int attempts = 3;
  for (int attempt = 1; attempt <= attempts; ++attempt) {
    guard_node_ = d.node_;
    guard_boots_ = d.boots_;
    const bool done = DriveSetup(*this, d).run();
    guard_node_ = 0;
    if (done) return;
    if (wait_until(bus_.now() + detail::seconds(cfg_.bus.boot_timeout), &Master::all_booted) == Wait::BusFailed)
      bus_failed(bus_, "waiting for boot-up");
  }
  throw BringUpError(BringUpFailure::RebootedDuringConfiguration, d.node_, 0, 0, attempts,
                     fmt::format("node {}: rebooted during configuration {} times", d.node_, attempts));
}

void Master::configure() {
  running_ = false;
  reset_nodes();
  try {
    for (auto& d : drives_) configure_with_retries(d);
  } catch (...) {
    guard_node_ = 0;
    throw;
  }
}

void Master::start() {
  for (auto& d : drives_)
    if (!send_nmt(NmtCommand::Start, d.node_)) bus_failed(bus_, "NMT start");
  if (cfg_.bus.heartbeat_period > 0) {
    // The heartbeat says when each node really is operational.
    const double wait = std::max(cfg_.bus.boot_timeout, 3 * cfg_.bus.heartbeat_period);
    if (wait_until(bus_.now() + detail::seconds(wait), &Master::all_operational) == Wait::BusFailed)
      bus_failed(bus_, "waiting for heartbeats");
    for (auto& d : drives_)
      if (d.nmt_ != NmtState::Operational)
        throw BringUpError(BringUpFailure::NotOperational, d.node_, 0, 0, static_cast<std::uint32_t>(d.nmt_),
                           fmt::format("node {}: no heartbeat in state operational after NMT start (last state: {})",
                                       d.node_, to_string(d.nmt_)));
  }
  const can::Nanos now = bus_.now();
  for (auto& d : drives_) {
    d.last_hb_ = now;
    d.syncs_since_tpdo_ = 0;
    d.goal_ = Cia402Goal::DisableVoltage;
    d.health_ = Health{};
    d.reason_[0] = '\0';
  }
  next_hb_ = now;
  running_ = true;
}

void Master::stop() {
  running_ = false;
  for (auto& d : drives_)
    if (!send_nmt(NmtCommand::EnterPreOperational, d.node_)) bus_failed(bus_, "NMT enter pre-operational");
}

}  // namespace lindelta::canopen
