// Bring-up: NMT reset, boot-up, each drive configured (drive_setup.cpp), NMT
// start confirmed by heartbeat; and leaving the bus again (release).
#include <fmt/format.h>

#include <algorithm>

#include "drive_setup.hpp"
#include "lindelta/canopen/master.hpp"
#include "lindelta/canopen/pdo.hpp"
#include "reason.hpp"
#include "seconds.hpp"

namespace lindelta::canopen {

Master::~Master() {
  if (!needs_release_) return;
  try {
    release();
  } catch (...) {  // a destructor must not throw; release() reports, it does not throw for the bus
  }
}

bool Master::all_booted() const {
  return std::all_of(drives_.begin(), drives_.end(), [](const DriveProxy& d) { return d.booted_; });
}
bool Master::all_operational() const {
  return std::all_of(drives_.begin(), drives_.end(), [](const DriveProxy& d) { return d.nmt_ == NmtState::Operational; });
}

void Master::reset_nodes() {
  // Reset communication restarts what bring-up configures (PDOs, heartbeats,
  // 0x1016) and leaves the drive's application, and a homing reference, alone.
  const bool node = cfg_.bus.reset == NmtReset::Node;
  for (auto& d : drives_) {
    d.booted_ = false;
    d.nmt_ = NmtState::Unknown;
    check(send_nmt(node ? NmtCommand::ResetNode : NmtCommand::ResetCommunication, d.node_),
          node ? "NMT reset node" : "NMT reset communication");
    consumer_[static_cast<std::size_t>(by_node_[d.node_])] = {};  // the reset puts the drive's own 0x1016 back
  }
  const Wait w = wait_until(bus_.now() + detail::seconds(cfg_.bus.boot_timeout), &Master::all_booted);
  if (w != Wait::Timeout) check(w, "waiting for boot-up");
  std::string missing;
  int first = 0;
  for (auto& d : drives_)
    if (!d.booted_) {
      missing += (missing.empty() ? "" : ", ") + std::to_string(d.node_);
      if (!first) first = d.node_;
    }
  if (!missing.empty())
    throw BringUpError(BringUpFailure::NoBootUp, first, 0, 0, 0,
                       fmt::format("node {}: no boot-up message within {:.1f} s after NMT reset {} (is the drive "
                                   "powered and on {}, with the right node id and bit rate?)",
                                   missing, cfg_.bus.boot_timeout, node ? "node" : "communication", bus_.name()));
}

struct Master::SetupLinkImpl final : detail::SetupLink {
  Master& m;
  explicit SetupLinkImpl(Master& master) : m(master) {}

  // A transfer's end as the set-up sees it: a reboot or a cancel thrown, the
  // drive's abort code returned, any other failure thrown as SdoFailed.
  std::uint32_t finish(int node, SdoDirection dir, std::uint16_t index, std::uint8_t sub, Transfer t,
                       std::span<const std::uint8_t> data) const {
    if (t.end == Transfer::End::Rebooted) throw detail::NodeRebooted{};
    if (t.end == Transfer::End::Cancelled) m.throw_cancelled(node, index, sub);
    const std::uint32_t abort = t.end == Transfer::End::Failed && t.failure == SdoFailure::AbortedByDrive ? t.abort_code : 0;
    if (t.end == Transfer::End::Failed && !abort) throw BringUpError(m.sdo_error(node, dir, index, sub, t, data));
    return abort;
  }
  std::uint32_t upload(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t& abort) override {
    Transfer t = m.transfer(node, SdoDirection::Upload, index, sub);
    const auto data = m.sdo_.data();
    if (t.end == Transfer::End::Done && (data.empty() || data.size() > 4)) t = {Transfer::End::Failed, SdoFailure::BadLength, 0};
    abort = finish(node, SdoDirection::Upload, index, sub, t, {});
    return abort ? 0 : get_le(data.data(), static_cast<int>(data.size()));
  }
  void download(int node, std::uint16_t index, std::uint8_t sub, std::span<const std::uint8_t> data,
                std::uint32_t& abort) override {
    abort = finish(node, SdoDirection::Download, index, sub, m.transfer(node, SdoDirection::Download, index, sub, data), data);
  }
  SdoError aborted(int node, SdoDirection dir, std::uint16_t index, std::uint8_t sub, std::uint32_t abort,
                   std::span<const std::uint8_t> data) const override {
    return m.sdo_error(node, dir, index, sub, {Transfer::End::Failed, SdoFailure::AbortedByDrive, abort}, data);
  }
  void pause(int node, can::Nanos t) override {
    const can::Nanos until = m.bus_.now() + t;
    while (m.bus_.now() < until) {
      const Wait w = m.receive_one(until - m.bus_.now());
      if (w == Wait::Cancelled) m.throw_cancelled(node);
      m.check(w, "waiting");
    }
  }
  can::Nanos now() const override { return m.bus_.now(); }
  void consumer_changed(int node, std::uint8_t sub, std::uint32_t before) override {
    m.consumer_[static_cast<std::size_t>(m.by_node_[node])] = {sub, before, true};
  }
  void fault_cleared(int node, std::uint16_t code) override { m.cleared_.push_back({node, code}); }
};

void Master::configure_with_retries(DriveProxy& d) {
  // A node can send a boot-up after we already saw one (its power-on boot-up crossing
  // our reset on the bus): then it lost what we wrote, so configure it again.
  constexpr int attempts = 3;
  const AxisConfig& axis = cfg_.axes[static_cast<std::size_t>(by_node_[d.node_])];
  for (int attempt = 1; attempt <= attempts; ++attempt) {
    guard_node_ = d.node_;
    guard_boots_ = d.boots_;
    try {
      SetupLinkImpl link(*this);
      const detail::DriveSetupResult r = detail::DriveSetup(link, cfg_, axis, period_).run();
      guard_node_ = 0;
      d.scale_.rated_torque = r.rated_torque;
      d.fb_.position_counts = r.position_counts;
      d.fb_.position = d.scale_.to_metres(r.position_counts);
      d.fb_.statusword = r.statusword;
      d.fb_.state = decode_state(r.statusword);
      d.mode_shown_ = mode_value(cfg_.mode);
      d.homing_ = HomingStatus{};
      d.cw_bits_ = 0;
      d.homing_start_ = false;
      if (d.encoder_ == EncoderKind::Incremental) {
        d.referenced_ = r.referenced;
        d.ref_note_[0] = '\0';
        if (!r.referenced)
          detail::set_first(d.ref_note_, "never homed since the drive's power-up (statusword bit 12 clear in homing mode)");
      }
      return;
    } catch (const detail::NodeRebooted&) {
      guard_node_ = 0;
    }
    consumer_[static_cast<std::size_t>(by_node_[d.node_])] = {};  // the reboot put 0x1016 back itself
    const Wait w = wait_until(bus_.now() + detail::seconds(cfg_.bus.boot_timeout), &Master::all_booted);
    if (w != Wait::Timeout) check(w, "waiting for boot-up");
  }
  throw BringUpError(BringUpFailure::RebootedDuringConfiguration, d.node_, 0, 0, attempts,
                     fmt::format("node {}: rebooted during configuration {} times", d.node_, attempts));
}

void Master::configure() {
  running_ = false;
  heartbeat_on_ = false;
  cleared_.clear();
  emcy_count_ = 0;
  needs_release_ = true;
  cyc_drive_ = -1;
  cyc_sdo_ = SdoClient{};
  configuring_ = true;
  try {
    reset_nodes();
    for (auto& d : drives_) configure_with_retries(d);
  } catch (...) {
    guard_node_ = 0;
    configuring_ = false;
    throw;
  }
  configuring_ = false;
}

void Master::start() {
  for (auto& d : drives_) check(send_nmt(NmtCommand::Start, d.node_), "NMT start");
  const can::Nanos now = bus_.now();
  // The drives watch the master's heartbeat from their first one on: it runs from here.
  next_hb_ = now;
  heartbeat_on_ = cfg_.produce_heartbeat && cfg_.bus.heartbeat_period > 0;
  if (cfg_.bus.heartbeat_period > 0) {
    // The heartbeat says when each node really is operational.
    const double wait = std::max(cfg_.bus.boot_timeout, 3 * cfg_.bus.heartbeat_period);
    const Wait w = wait_until(bus_.now() + detail::seconds(wait), &Master::all_operational);
    if (w != Wait::Timeout) check(w, "waiting for heartbeats");
    for (auto& d : drives_)
      if (d.nmt_ != NmtState::Operational)
        throw BringUpError(BringUpFailure::NotOperational, d.node_, 0, 0, static_cast<std::uint32_t>(d.nmt_),
                           fmt::format("node {}: no heartbeat in state operational after NMT start (last state: {})",
                                       d.node_, to_string(d.nmt_)));
  }
  const can::Nanos t = bus_.now();
  for (auto& d : drives_) {
    d.last_hb_ = t;
    d.syncs_since_tpdo_ = 0;
    d.goal_ = Cia402Goal::DisableVoltage;
    d.health_ = Health{};
    d.reason_[0] = '\0';
    d.have_position_ = false;  // no jump is measured across the bring-up
  }
  running_ = true;
}

ReleaseResult Master::release() {
  ReleaseResult r;
  running_ = false;  // no more SYNC or RPDOs
  uncancellable_ = true;  // never cancelled
  for (auto& d : drives_)
    if (send_nmt(NmtCommand::EnterPreOperational, d.node_) != Wait::Done) r.nmt_failed.push_back(d.node_);
  for (std::size_t i = 0; i < consumer_.size(); ++i) {
    ConsumerEntry& c = consumer_[i];
    if (!c.changed) continue;
    std::uint8_t b[4];
    put_le(b, c.before, 4);
    const Transfer t = transfer(drives_[i].node_, SdoDirection::Download, od::consumer_heartbeat, c.sub, {b, 4});
    if (t.end == Transfer::End::Done) c.changed = false;
    else r.restore_failed.push_back(sdo_error(drives_[i].node_, SdoDirection::Download, od::consumer_heartbeat, c.sub, t, {b, 4}));
  }
  heartbeat_on_ = false;  // only now: no drive watches it any more
  uncancellable_ = false;
  needs_release_ = false;
  return r;
}

}  // namespace lindelta::canopen
