// SimDrive's parts and the wiring between them (private to src/sim/). Each
// part lives in its own file: object_dictionary (storage), sdo_server,
// nmt_slave, power_state (CiA 402, canopen's encoding), pdo_engine,
// error_state (0x1001, 0x1003, EMCY), motion (mechanics), holding_brake.
// The drive's own behaviour is split by concern: drive.cpp routes frames and
// time, drive_objects.cpp holds the object dictionary's content and write
// rules, drive_cia402.cpp what state changes do to the motor,
// drive_supervision.cpp the monitoring (heartbeat, SYNC, following error),
// drive_faults.cpp the fault-injection switches.
#pragma once
#include <cstdint>

#include "delayed_frames.hpp"
#include "error_state.hpp"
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
  bool power_stage = true;    // the power stage has its supply (false: fault 0x3220 until restored)
  bool position_error = false;  // the following error seen is beyond 0x6065 whatever the motion
  std::uint32_t refused_modes = 0;  // 0x6502 bits of modes whose 0x6060 write is refused
  can::Nanos sdo_delay{0};
  std::uint16_t abort_index = 0;
  std::uint8_t abort_sub = 0;
  std::uint32_t abort_code = 0;
  bool abort_writes_only = false;
  std::uint16_t force_set = 0, force_clear = 0;  // statusword bits
  // Homing going wrong.
  bool homing_no_switch = false;   // the switches never turn on
  bool homing_no_bit12 = false;    // bit 12 never set
  bool homing_instant = false;     // completes at once where it stands
  double homing_error_after = -1;  // [s] into the homing: bit 13 (< 0: never)
};

// A homing under way (drive_homing.cpp): up to three stages, each a motion in
// one direction at one of the two speeds until an event; the last stage's
// event is the home position.
struct HomingRun {
  enum class Phase : std::uint8_t { Idle, Moving, Stopping, Done, Error };
  enum class Until : std::uint8_t { HomeOn, HomeOff, LowOn, LowOff, HighOn, HighOff, Index, HardStop };
  struct Stage {
    int dir = 1;    // +1 toward positive counts
    int speed = 1;  // 0x6099 sub-index: 1 search for switch, 2 search for zero
    Until until = Until::Index;
  };
  Phase phase = Phase::Idle;
  std::array<Stage, 3> stages{};
  int count = 0, stage = 0;
  bool homed = false;       // referenced: bit 12 in homing mode
  bool completed = false;   // this homing ended at its home (bit 12 unless it is withheld)
  double t = 0;             // [s] since the start
  double blocked_for = 0;   // [s] at the torque limit without turning
  double prev_angle = 0;
  std::array<bool, 3> prev{};  // home, low, high switch readings at prev_angle
  can::Nanos homed_at{0};
  double home_angle = 0;
  std::uint32_t noise = 12345;  // the switches' chatter (a fixed LCG: reproducible)
};

namespace emcy_code {
constexpr std::uint16_t communication = 0x8100;  // left Operational while driving the motor
constexpr std::uint16_t heartbeat = 0x8130;      // the consumed heartbeat was lost
constexpr std::uint16_t pdo_length = 0x8210;     // RPDO shorter than its mapping
constexpr std::uint16_t sync_parameter = 0x6320; // SYNC period disagrees with 0x60C2
constexpr std::uint16_t following_error = 0x8611;
constexpr std::uint16_t sync_lost = 0x8700;      // sync controller: no SYNC
constexpr std::uint16_t power_stage = 0x3220;    // DC link under-voltage
}  // namespace emcy_code

struct SimDrive::Impl final : detail::ObjectAccess, detail::PdoSink {
  Impl(can::Bus& b, const DriveParams& p);

  can::Bus& bus;
  const DriveParams prm;
  const DriveProfile& prof;
  detail::ObjectDictionary od;
  // The drive's own objects, found once (entries never move after set-up).
  struct Hot {
    detail::Entry *cw, *sw, *mode_op, *mode_disp, *pos, *vel, *tq, *target_pos, *target_tq, *tq_off, *max_tq,
        *err_code, *err_reg, *hb_time, *ip_value, *ip_index, *fe_window, *fe_time, *qs_option, *hb_consumer,
        *halt_option, *fault_option, *profile_decel, *qs_decel, *sync_cob, *emcy_cob, *cycle_period,
        *error_behaviour, *abort_connection, *history_count, *rated, *home_off, *homing_method, *homing_speed1,
        *homing_speed2, *homing_accel;
  } o{};
  detail::NmtSlave nmt;
  detail::PowerState power;
  detail::SdoServer sdo;
  detail::PdoEngine pdo;
  detail::ErrorState errors;
  detail::Motion motion;
  detail::HoldingBrake brake;
  // The power stage: off, driving the motor, or holding it (at standstill,
  // after a disable) until the brake has closed.
  enum class Stage : std::uint8_t { Off, On, HoldForBrake } stage = Stage::Off;
  bool halted = false;  // Operation enabled with Halt (bit 8): stopping or stopped
  detail::DelayedFrames late;
  InjectedFaults inj;
  bool fault_present = false;  // a persistent fault: a reset cannot clear it yet
  // 0x6060 written, 0x6061 to follow at mode_due.
  bool mode_pending = false;
  std::int8_t pending_mode = 0;
  can::Nanos mode_due{0};
  // Monitoring.
  bool sync_seen = false;  // a SYNC since operational (SYNC-loss watch armed)
  can::Nanos last_sync{0};
  int sync_off_count = 0;  // SYNC periods in a row off 0x60C2
  bool fe_over = false;    // beyond the following error window since fe_since
  can::Nanos fe_since{0};
  SyncRecord sync_rec;
  std::uint32_t rpdo_count = 0, emcy_count = 0;
  can::Nanos now{0};
  // The encoder: the position the drive reports is motion.counts() + enc_offset
  // (incremental: 0 at power-up; homing moves it so the home position reads 0x607C).
  double enc_offset = 0;
  HomingRun homing;

  // drive_objects.cpp
  void build_objects();
  void add_communication_objects();
  void add_pdo_objects();
  void add_drive_objects();
  void bind_objects();
  std::uint32_t read_object(std::uint16_t index, std::uint8_t sub, const detail::Entry*& out) noexcept override;
  std::uint32_t write_object(std::uint16_t index, std::uint8_t sub, const std::uint8_t* data,
                             std::size_t n) noexcept override;
  std::uint32_t may_download(std::uint16_t index, std::uint8_t sub) noexcept override;
  void rpdo_value(detail::Entry& e, const std::uint8_t* data, int bytes) noexcept override;
  std::uint32_t write_mode(std::uint32_t v) noexcept;  // 0x6060, by SDO or RPDO
  void refresh() noexcept;         // actual values into the dictionary
  void store_errors() noexcept;    // 0x1001, 0x1003, 0x603F from `errors`
  double period() const noexcept;  // 0x60C2 [s]
  std::int8_t mode() const noexcept { return static_cast<std::int8_t>(o.mode_disp->u32()); }
  double rated_torque() const noexcept { return o.rated->u32() / 1000.0; }  // [N·m] 0x6076 (writable)

  // drive.cpp
  void send(const can::Frame& f) noexcept;
  void respond(const can::Frame& f) noexcept;  // an SDO answer, after the latency
  void send_emcy(const canopen::Emcy& e) noexcept;
  void reset(bool communication_only, can::Nanos t) noexcept;
  void handle(const can::Frame& f, can::Nanos t) noexcept;
  void on_nmt(const can::Frame& f) noexcept;
  void on_sync() noexcept;
  void tick(can::Nanos t) noexcept;

  // drive_cia402.cpp
  void raise_error(std::uint16_t code) noexcept;     // EMCY, 0x1001 / 0x1003 (no state change)
  void enter_fault(std::uint16_t code) noexcept;     // and a fault (transition 13)
  void controlword(std::uint16_t c) noexcept;
  void command(canopen::Cia402Command c) noexcept;  // the drive's own (0x6007)
  void after_transition(canopen::Cia402State from) noexcept;
  void power_off() noexcept;
  double deceleration(std::int32_t ramp) const noexcept;  // [rad/s²] of ramp code 1-4 (0 = torque limit)
  std::uint16_t statusword() const noexcept;
  double torque(double dt) noexcept;
  double following_error() const noexcept;  // [counts] |target − actual| as the drive sees it

  // drive_homing.cpp
  double reported_counts() const noexcept { return motion.counts() + enc_offset; }
  void encoder_reset() noexcept;             // power-on, reset node, reboot
  void homing_start() noexcept;              // bit 4's rising edge in Operation enabled, mode 6
  void homing_interrupt() noexcept;          // bit 4 falling, Halt, or leaving Operation enabled
  void homing_tick(double dt) noexcept;      // each torque(dt) while enabled in mode 6
  void homing_begin_stage() noexcept;
  bool homing_event(const HomingRun::Stage& st, double from, double to, double& at) noexcept;
  void homing_found(double angle) noexcept;
  void homing_error() noexcept;
  bool switch_on(int which, double angle) noexcept;  // 0 home, 1 low limit, 2 high limit
  std::uint16_t homing_bits() const noexcept;        // statusword bits 10, 12, 13 in mode 6
  double rad_per_s(std::uint16_t index, std::uint8_t sub) const noexcept;  // a 0x6099 / 0x609A value

  // drive_supervision.cpp
  void supervise(can::Nanos t) noexcept;  // from tick(): heartbeat, SYNC loss, following error
  void check_sync_period() noexcept;      // from on_sync()
  // A communication error: EMCY, then 0x6007 (abort connection) and, if
  // `nmt_behaviour`, 0x1029 (NMT error behaviour).
  void communication_error(std::uint16_t code, bool nmt_behaviour) noexcept;
  void leaving_operational() noexcept;    // before an NMT command takes it out of Operational
};

}  // namespace lindelta::sim
