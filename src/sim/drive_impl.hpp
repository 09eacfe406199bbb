// SimDrive's parts and the wiring between them (private to src/sim/). Each
// part lives in its own file: object_dictionary (storage), drive_objects
// (which objects exist and what writing them does), sdo_server, nmt_slave,
// power_state (CiA 402, canopen's encoding), pdo_engine, motion (mechanics);
// drive.cpp routes frames and time through them, drive_faults.cpp holds the
// fault-injection switches.
#pragma once
#include <cstdint>

#include "delayed_frames.hpp"
#include "holding_brake.hpp"
#include "lindelta/sim/drive.hpp"
#include "motion.hpp"
#include "nmt_slave.hpp"
#include "object_dictionary.hpp"
#include "pdo_engine.hpp"
#include "power_state.hpp"
#include "sdo_server.hpp"

namespace lindelta::sim {

// Faults injected by tests and fault scripts (drive_faults.cpp).
struct InjectedFaults {
  bool heartbeat = true;      // the heartbeat producer runs
  bool boots = true;          // sends its boot-up after a reset
  bool silent = false;        // ignores every frame, sends nothing
  bool mode_stuck = false;    // 0x6061 keeps the old mode
  bool mapping_read_only = false;
  bool short_tpdo = false;    // TPDOs one byte short
  std::uint32_t refused_modes = 0;  // 0x6502 bits of modes whose 0x6060 write is refused
  can::Nanos sdo_delay{0};
  std::uint16_t abort_index = 0;
  std::uint8_t abort_sub = 0;
  std::uint32_t abort_code = 0;
  bool abort_writes_only = false;
  std::uint16_t force_set = 0, force_clear = 0;  // statusword bits
};

struct SimDrive::Impl final : detail::ObjectAccess, detail::PdoSink {
  Impl(can::Bus& b, const DriveParams& p);

  can::Bus& bus;
  const DriveParams prm;
  detail::ObjectDictionary od;
  // The drive's own objects, found once (entries never move after set-up).
  struct Hot {
    detail::Entry *cw, *sw, *mode_op, *mode_disp, *pos, *vel, *tq, *target_pos, *target_tq, *tq_off, *max_tq,
        *err_code, *err_reg, *hb_time, *ip_value, *ip_index, *fe_window, *qs_option, *hb_consumer, *halt_option,
        *fault_option, *profile_decel, *qs_decel;
  } o{};
  detail::NmtSlave nmt;
  detail::PowerState power;
  detail::SdoServer sdo;
  detail::PdoEngine pdo;
  detail::Motion motion;
  detail::HoldingBrake brake;
  // The power stage: off, driving the motor, or holding it (at standstill,
  // after a disable) until the brake has closed.
  enum class Stage : std::uint8_t { Off, On, HoldForBrake } stage = Stage::Off;
  bool halted = false;  // Operation enabled with Halt (bit 8): stopping or stopped
  detail::DelayedFrames late;
  InjectedFaults inj;
  bool fault_present = false;  // a persistent fault: a reset cannot clear it yet
  SyncRecord sync_rec;
  std::uint32_t rpdo_count = 0, emcy_count = 0;
  can::Nanos now{0};

  // drive_objects.cpp
  void build_objects();
  std::uint32_t read_object(std::uint16_t index, std::uint8_t sub, const detail::Entry*& out) noexcept override;
  std::uint32_t write_object(std::uint16_t index, std::uint8_t sub, const std::uint8_t* data,
                             std::size_t n) noexcept override;
  std::uint32_t may_download(std::uint16_t index, std::uint8_t sub) noexcept override;
  void rpdo_value(detail::Entry& e, const std::uint8_t* data, int bytes) noexcept override;
  void refresh() noexcept;  // actual values into the dictionary
  double period() const noexcept;  // 0x60C2 [s]
  std::int8_t mode() const noexcept { return static_cast<std::int8_t>(o.mode_disp->u32()); }

  // drive.cpp
  void send(const can::Frame& f) noexcept;
  void respond(const can::Frame& f) noexcept;  // an SDO answer, late if so injected
  void emcy(std::uint16_t code, std::uint8_t reg) noexcept;
  void enter_fault(std::uint16_t code) noexcept;
  void controlword(std::uint16_t c) noexcept;
  // What a change of CiA 402 state does to the power stage and the motor.
  void after_transition(canopen::Cia402State from) noexcept;
  void power_off() noexcept;
  double deceleration(std::int32_t ramp) const noexcept;  // [rad/s²] of ramp code 1-4 (0 = torque limit)
  std::uint16_t statusword() const noexcept;
  void reset(bool communication_only, can::Nanos t) noexcept;
  void handle(const can::Frame& f, can::Nanos t) noexcept;
  void on_sync() noexcept;
  void tick(can::Nanos t) noexcept;
  double torque(double dt) noexcept;
};

}  // namespace lindelta::sim
