// The drive's NMT slave (CiA 301 §7.3.2): boot-up after a reset, the NMT
// commands, the heartbeat producer (0x1017) and the heartbeat consumer
// (0x1016:1, node << 16 | time in ms). Timing only; what a reset or a lost
// heartbeat does to the drive is the drive's.
#pragma once
#include <cstdint>

#include "lindelta/can/frame.hpp"
#include "lindelta/canopen/objects.hpp"

namespace lindelta::sim::detail {

class NmtSlave {
 public:
  enum class Reset : std::uint8_t { None, Node, Communication };

  canopen::NmtState state() const noexcept;  // Unknown until booted
  bool booted() const noexcept { return state_ != kBooting; }
  bool operational() const noexcept { return state_ == canopen::NmtState::Operational; }
  bool stopped() const noexcept { return state_ == canopen::NmtState::Stopped; }

  // Reset (power-on, NMT reset): not booted; boot-up due `boot_delay` from now.
  void reset(can::Nanos now, can::Nanos boot_delay) noexcept;
  // True once, when the boot-up is due.
  bool boot_due(can::Nanos now) noexcept;
  // Booted: pre-operational, first heartbeat one producer period from now.
  void boot(can::Nanos now, std::uint32_t heartbeat_ms) noexcept;
  // An NMT command frame (ignored while booting or addressed elsewhere): the
  // state change is made here, a requested reset is returned for the drive.
  Reset command(const can::Frame& f, std::uint8_t node) noexcept;

  // The NMT state a communication error puts it in (0x1029), once booted.
  void enter(canopen::NmtState s) noexcept {
    if (booted()) state_ = s;
  }

  // Producer: true when a heartbeat is due now (and schedules the next).
  bool heartbeat_due(can::Nanos now, std::uint32_t period_ms) noexcept;
  void restart_heartbeat(can::Nanos now, std::uint32_t period_ms) noexcept;

  // Consumer: a heartbeat of the consumed node was heard.
  void heard(can::Nanos now) noexcept;
  // True once when, monitoring (after a first heartbeat) in operational, the
  // consumed node has been silent longer than its time.
  bool consumer_timed_out(can::Nanos now, std::uint32_t entry) noexcept;

 private:
  static constexpr canopen::NmtState kBooting = canopen::NmtState::Unknown;
  canopen::NmtState state_ = kBooting;
  bool boot_pending_ = false;
  can::Nanos boot_at_{0}, next_hb_{0};
  bool heard_ = false;  // consumer monitoring starts with the first heartbeat
  can::Nanos last_heard_{0};
};

}  // namespace lindelta::sim::detail
