#include "nmt_slave.hpp"

namespace lindelta::sim::detail {

using canopen::NmtCommand;
using canopen::NmtState;
using std::chrono::milliseconds;

NmtState NmtSlave::state() const noexcept { return state_; }

void NmtSlave::reset(can::Nanos now, can::Nanos boot_delay) noexcept {
  state_ = kBooting;
  boot_pending_ = true;
  boot_at_ = now + boot_delay;
  heard_ = false;
}

bool NmtSlave::boot_due(can::Nanos now) noexcept {
  if (!boot_pending_ || now < boot_at_) return false;
  boot_pending_ = false;
  return true;
}

void NmtSlave::boot(can::Nanos now, std::uint32_t heartbeat_ms) noexcept {
  state_ = NmtState::PreOperational;
  next_hb_ = now + milliseconds(heartbeat_ms);
}

NmtSlave::Reset NmtSlave::command(const can::Frame& f, std::uint8_t node) noexcept {
  if (f.len < 2 || (f.data[1] != 0 && f.data[1] != node) || !booted()) return Reset::None;
  switch (static_cast<NmtCommand>(f.data[0])) {
    case NmtCommand::Start: state_ = NmtState::Operational; break;
    case NmtCommand::Stop: state_ = NmtState::Stopped; break;
    case NmtCommand::EnterPreOperational: state_ = NmtState::PreOperational; break;
    case NmtCommand::ResetNode: return Reset::Node;
    case NmtCommand::ResetCommunication: return Reset::Communication;
  }
  return Reset::None;
}

bool NmtSlave::heartbeat_due(can::Nanos now, std::uint32_t period_ms) noexcept {
  if (!booted() || period_ms == 0 || now < next_hb_) return false;
  next_hb_ += milliseconds(period_ms);
  if (next_hb_ <= now) next_hb_ = now + milliseconds(period_ms);
  return true;
}

void NmtSlave::restart_heartbeat(can::Nanos now, std::uint32_t period_ms) noexcept {
  next_hb_ = now + milliseconds(period_ms);
}

void NmtSlave::heard(can::Nanos now) noexcept {
  heard_ = true;
  last_heard_ = now;
}

bool NmtSlave::consumer_timed_out(can::Nanos now, std::uint32_t entry) noexcept {
  const std::uint32_t ms = entry & 0xFFFF;
  if (!(entry >> 16 & 0x7F) || !ms || !heard_ || !operational() || now - last_heard_ <= milliseconds(ms)) return false;
  heard_ = false;
  return true;
}

}  // namespace lindelta::sim::detail
