// The CANopen master (CiA 301 + CiA 402) for lindelta's drives on one bus.
//
// Set-up (blocks, allocates, throws): configure() resets each node (NMT),
// waits for its boot-up and configures it step by step (0x1000, 0x6502,
// 0x6076, PDOs the CiA 301 way, 0x60C2, 0x1006, heartbeats, the mode with Halt
// clear confirmed by 0x6061); start() switches the nodes to operational. A
// failure throws BringUpError (what failed, on which node and object); the
// SDO helpers throw SdoError. docs/canopen.md gives the order and what is
// tolerated.
//
// Per cycle (noexcept, no allocation, no lock): read(now) drains the received
// frames into the drive proxies and checks heartbeats; the caller computes its
// setpoints through drive(i); write(now) sends each drive's RPDO and then one
// SYNC, so every axis's setpoint lands in the same SYNC period. The caller
// schedules write() at fixed absolute times (no drift).
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "lindelta/can/bus.hpp"
#include "lindelta/can/error_frame.hpp"
#include "lindelta/canopen/bring_up_error.hpp"
#include "lindelta/canopen/bus_budget.hpp"
#include "lindelta/canopen/drive_proxy.hpp"
#include "lindelta/canopen/master_config.hpp"
#include "lindelta/canopen/sdo_client.hpp"
#include "lindelta/canopen/sdo_error.hpp"

namespace lindelta::canopen {

struct MasterStats {
  std::uint64_t cycles = 0;
  std::uint64_t frames = 0;       // received
  std::uint64_t unexpected = 0;   // a COB-ID nobody here expects
  std::uint64_t malformed = 0;    // an expected COB-ID with the wrong length / RTR
  std::uint64_t tx_full = 0;      // sends refused with a full buffer (ENOBUFS)
  std::uint64_t tx_errors = 0;
  std::uint64_t rx_errors = 0;
  std::uint64_t error_frames = 0;
  can::BusErrors bus;             // conditions seen since start (ORed)
  bool bus_off = false;           // live until an error frame reports a restart
};

class Master {
 public:
  // Validates the configuration (validate(): throws std::invalid_argument naming the field).
  Master(can::Bus& bus, MasterConfig config);

  // Throw BringUpError.
  void configure();
  void start();
  // NMT pre-operational for all nodes (set-up path).
  void stop();

  void read(can::Nanos now) noexcept;
  void write(can::Nanos now) noexcept;

  std::size_t size() const noexcept { return drives_.size(); }
  DriveProxy& drive(std::size_t i) noexcept { return drives_[i]; }
  const DriveProxy& drive(std::size_t i) const noexcept { return drives_[i]; }
  const MasterStats& stats() const noexcept { return stats_; }
  const MasterConfig& config() const noexcept { return cfg_; }
  const BusBudget& budget() const noexcept { return budget_; }
  bool running() const noexcept { return running_; }
  bool all_enabled() const noexcept;
  // All drives healthy and the bus fine; reason() names the first problem.
  bool healthy() const noexcept;
  const char* reason() const noexcept;

  // Blocking SDO helpers (set-up only, never in the cycle). A failed transfer
  // throws SdoError; sdo_try_write returns the drive's abort code (0: done) instead.
  std::vector<std::uint8_t> sdo_upload(int node, std::uint16_t index, std::uint8_t sub);
  void sdo_download(int node, std::uint16_t index, std::uint8_t sub, std::span<const std::uint8_t> data);
  std::uint32_t sdo_read_u32(int node, std::uint16_t index, std::uint8_t sub);  // 1..4 bytes, zero-extended
  void sdo_write(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes);
  std::uint32_t sdo_try_write(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes);

 private:
  friend class DriveSetup;

  // How a blocking transfer ended (master_sdo.cpp); never thrown, the caller decides.
  struct Transfer {
    enum class End : std::uint8_t { Done, Failed, Rebooted } end = End::Done;
    SdoFailure failure = SdoFailure::AbortedByDrive;  // if Failed
    std::uint32_t abort_code = 0;
  };
  Transfer transfer(int node, SdoDirection dir, std::uint16_t index, std::uint8_t sub,
                    std::span<const std::uint8_t> data = {});
  SdoError sdo_error(int node, SdoDirection dir, std::uint16_t index, std::uint8_t sub, const Transfer& t,
                     std::span<const std::uint8_t> data = {}) const;
  enum class Wait : std::uint8_t { Done, Timeout, BusFailed };
  Wait wait_until(can::Nanos deadline, bool (Master::*done)() const);
  // One frame in (or the timeout): false if the bus failed.
  bool receive_one(can::Nanos timeout);
  bool send_nmt(NmtCommand c, int node);
  void dispatch(const can::Frame& f, can::Nanos now) noexcept;
  DriveProxy* find(int node) noexcept;
  bool all_booted() const;
  bool all_operational() const;
  void reset_nodes();
  void configure_with_retries(DriveProxy& d);

  can::Bus& bus_;
  MasterConfig cfg_;
  std::vector<DriveProxy> drives_;
  std::array<std::int8_t, 128> by_node_{};
  BusBudget budget_{};
  MasterStats stats_{};
  SdoClient sdo_;
  bool running_ = false;
  can::Nanos next_hb_{0};
  int guard_node_ = 0;             // the node being configured ...
  std::uint32_t guard_boots_ = 0;  // ... and its boot-up count when that started
  double period_ = 1e-3;
};

}  // namespace lindelta::canopen
