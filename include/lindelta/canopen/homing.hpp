// The master's side of CiA 402 homing (mode 6) for one drive, advanced in
// the cycle by Master::read() and Master::write(), never waiting:
//
//   Configuring  SDO in the cycle (SdoScript): 0x6060 = 6 confirmed by 0x6061;
//                0x6098 method, 0x6099:01/02 speeds, 0x609A acceleration,
//                0x607C home offset, each written and read back
//   Ready        configured, power off; waits for Operation enabled and the start
//   Running      bit 4 raised after a controlword with it clear (a real rising
//                edge); statusword bits 10 / 12 / 13 watched
//   Attained     bits 10 and 12 set, 13 clear: referenced; bit 4 low again
//   Failed       bit 13, homing.timeout, an SDO step, a drive fault, or abort
//   Restoring    once the power stage is off: 0x6060 = the run's mode, 0x6061 confirms
//   Done         over (attained or failed) and the run's mode back (restored)
//
// Which TPDO counts: the statusword sampled at the SYNC that latched the
// edge may or may not show the drive's reaction to it (drives differ), so
// that first TPDO counts only if it shows a change (bit 13, or bit 12 where
// it was clear before the edge: a drive that completes at once, method
// 35/37, is seen at once); from the second TPDO on every one counts. A
// drive homed before shows bit 12 until it has seen the edge: never taken
// for this homing's result.
#pragma once
#include <cstdint>

#include "lindelta/can/bus.hpp"

namespace lindelta::canopen {

enum class HomingPhase : std::uint8_t { Idle, Configuring, Ready, Running, Attained, Failed, Restoring, Done };
const char* to_string(HomingPhase p) noexcept;

struct HomingStatus {
  HomingPhase phase = HomingPhase::Idle;
  bool attained = false;         // this homing referenced the drive (kept through Restoring and Done)
  bool failed = false;           // it did not (kept through Restoring and Done)
  bool restored = false;         // Done, with the run's mode confirmed
  std::int8_t method = 0;
  std::uint16_t seen = 0;        // statusword bits 10, 12, 13 of every counted TPDO since the start (OR)
  std::uint16_t statusword = 0;  // the last one counted
  std::uint64_t begin_cycle = 0, start_cycle = 0, end_cycle = 0;  // master cycles: configuring, edge, attained/failed
  can::Nanos begin_at{0}, start_at{0}, end_at{0};
  std::int32_t counts_before = 0, counts_after = 0;  // 0x6064 at the edge, and once attained
  char reason[200] = {};         // why it failed ("node 2: ...")
};

}  // namespace lindelta::canopen
