// The CANopen master (CiA 301 + CiA 402) for lindelta's drives on one bus.
//
// Set-up (may block, allocate and throw std::runtime_error naming the node and
// the object): configure() resets each node (NMT), waits for its boot-up, checks
// 0x1000 / 0x6502 / 0x6076, remaps the PDOs the CiA 301 way, sets 0x60C2, 0x1006,
// the heartbeat producer 0x1017 and the mode (0x6060, Halt clear, confirmed by
// 0x6061); start() switches the nodes to operational.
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
#include <string>
#include <vector>

#include "lindelta/can/bus.hpp"
#include "lindelta/can/error_frame.hpp"
#include "lindelta/canopen/bus_budget.hpp"
#include "lindelta/canopen/drive_proxy.hpp"
#include "lindelta/canopen/pdo.hpp"
#include "lindelta/canopen/sdo_client.hpp"
#include "lindelta/canopen/master_config.hpp"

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

  // Blocking set-up helpers (never in the cycle); throw naming node and object.
  std::vector<std::uint8_t> sdo_upload(int node, std::uint16_t index, std::uint8_t sub);
  void sdo_download(int node, std::uint16_t index, std::uint8_t sub, std::span<const std::uint8_t> data);
  std::uint32_t sdo_read_u32(int node, std::uint16_t index, std::uint8_t sub);  // 1..4 bytes, zero-extended
  void sdo_write(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes);
  // Same, but returns the abort code (0 on success) instead of throwing for an abort.
  std::uint32_t sdo_try_write(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes);
  void nmt(NmtCommand c, std::uint8_t node) noexcept;

 private:
  void run_sdo(int node, const char* what);
  void send_blocking(const can::Frame& f, const char* what);
  void dispatch(const can::Frame& f, can::Nanos now) noexcept;
  void wait_until(can::Nanos deadline, bool (Master::*done)() const);
  void configure_drive(DriveProxy& d);
  void map_pdo(DriveProxy& d, bool rx, int n, const PdoMapping& m, std::uint32_t cob_id);
  DriveProxy* find(int node) noexcept;
  bool all_booted() const;
  bool all_operational() const;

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
