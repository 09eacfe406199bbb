// A simulated CiA 402 servo drive on any can::Bus: an object dictionary with
// the objects lindelta's master uses (0x1000, 0x1001, 0x1006, 0x1008, 0x1016, 0x1017,
// 0x1018, 0x1400-0x1403, 0x1600-0x1603, 0x1800-0x1803, 0x1A00-0x1A03, 0x603F,
// 0x6040/41, 0x605A, 0x605D, 0x605E, 0x6060/61, 0x6064, 0x6065, 0x606C, 0x6071,
// 0x6072, 0x6076, 0x6077, 0x607A, 0x607C, 0x6084, 0x6085, 0x6098, 0x6099, 0x609A, 0x60B2, 0x60C2, 0x6502),
// an SDO server (expedited and segmented),
// NMT with boot-up, heartbeat producer and consumer (a silent master faults
// it with EMCY 0x8130), EMCY on fault, PDOs as the master maps
// them (RPDO latched at SYNC, synchronous TPDO sent at SYNC) and the power
// state machine.
//
// Mechanics: torque(dt) is the torque the drive applies now (CSP: its own
// position loop on the target interpolated over 0x60C2, plus torque offset
// 0x60B2; CST: target torque 0x6071; quick stop, halt, fault reaction: a ramp
// to standstill, then holding position; otherwise 0), clamped to 0x6072. A
// holding brake holds the motor whenever the drive does not drive it. A plant couples it by calling torque(dt) and
// set_feedback(angle, velocity, torque) in motor units (rad, rad/s, N·m); for a
// slider d on a pulley r with the master's AxisConfig: angle = polarity·(d −
// home_offset)/r, velocity = polarity·ḋ/r, and the drive's torque acts on the
// slider's motor axis as polarity·torque(dt). Call torque(dt) once per plant
// step (it advances the drive's interpolation by dt). The CSP gains assume the
// motor sees DriveParams::inertia. step_motor(dt) uses a built-in
// single-inertia motor instead. A plant locks the motor while brake_engaged().
//
// Homing (mode 6, drive_homing.cpp): the methods of canopen/homing_config.hpp
// against the rail's sensors (RailSensors: home and limit switches, the
// index pulse once per motor revolution, switch bounce) and the hard stop
// (the torque rises: the drive sees it), with the position latched exactly
// at the edge or index as a drive's capture input does. An incremental
// encoder counts from 0 at power-up, a reset node and a reboot; an absolute
// one (and a homing reference on it) survives them.
//
// Everything after construction is noexcept and allocation-free.
#pragma once
#include <cstdint>
#include <memory>

#include "lindelta/can/bus.hpp"
#include "lindelta/canopen/cia402.hpp"
#include "lindelta/canopen/homing_config.hpp"
#include "lindelta/canopen/objects.hpp"
#include "lindelta/sim/drive_profile.hpp"

namespace lindelta::sim {

// What the drive's homing inputs see along its rail, in its motor angle θ
// [rad] (the angle the plant, or the built-in motor, gives it). A switch
// that is not `present` never triggers.
struct RailSensors {
  struct Switch {
    bool present = false;
    double edge = 0;            // [rad]
    bool active_above = false;  // on for θ > edge (else for θ < edge)
  };
  Switch home, limit_low, limit_high;  // limit_low: on below its edge, limit_high: above
  double index_phase = 0;              // [rad] an index pulse at θ = index_phase + 2πk
  double bounce = 0;                   // [rad] the switches chatter within this of their edges
  // The built-in motor's mechanical ends (a plant has its own): none if lo >= hi.
  double hard_low = 0, hard_high = 0;
};

struct DriveParams {
  std::uint8_t node = 1;
  double counts_per_rev = 131072;     // encoder
  double rated_torque = 1.27;         // [N·m], 0x6076 (stored in mN·m)
  double max_torque = 3.81;           // [N·m], initial 0x6072
  double inertia = 2e-4;              // [kg·m²] built-in motor, and the plant the loop gains assume
  double viscous = 0;                 // [N·m·s/rad] built-in motor friction
  double coulomb = 0;                 // [N·m]
  double bandwidth = 30;              // [Hz] CSP position loop
  double damping = 1.0;               // CSP loop damping ratio
  std::uint32_t supported_modes = 0x000002A0;  // homing, CSP, CST (0x6502): the modes it has the motion for
  canopen::EncoderKind encoder = canopen::EncoderKind::Absolute;
  RailSensors rail;
  // Timing, rules and stopping; lenient() keeps the drive instant and forgiving.
  DriveProfile profile = DriveProfile::lenient();
  // Factory PDO mapping: 0 = a typical drive's (RPDO1 controlword, TPDO1 statusword, ...);
  // 8 or 10 = RPDO1/TPDO1 already hold lindelta's CSP or CST mapping (with set_mapping_read_only).
  int fixed_mapping = 0;
};

// What the drive latched and sent at the last SYNC (for tests).
struct SyncRecord {
  std::uint32_t count = 0;       // SYNCs processed while operational
  bool rpdo_fresh = false;       // an RPDO arrived since the previous SYNC
  std::uint16_t controlword = 0;
  std::int32_t target_position = 0;
  std::int16_t torque_offset = 0;
  std::int16_t target_torque = 0;
  std::uint16_t statusword = 0;  // as sent in the TPDO
  std::int32_t position = 0;
  std::int16_t torque = 0;
  bool tpdo_sent = false;
};

class SimDrive {
 public:
  SimDrive(can::Bus& bus, const DriveParams& p);
  ~SimDrive();
  SimDrive(const SimDrive&) = delete;
  SimDrive& operator=(const SimDrive&) = delete;

  // Power on (as NMT reset node): boot-up message after boot_delay.
  void power_on(can::Nanos now) noexcept;
  // Drain this drive's bus (poll) and handle every frame, then tick().
  void process(can::Nanos now) noexcept;
  // For drives sharing one bus: hand each received frame to each drive, then tick each.
  void handle(const can::Frame& f, can::Nanos now) noexcept;
  void tick(can::Nanos now) noexcept;  // boot-up, heartbeat, late SDO answers, stop detection

  double torque(double dt) noexcept;
  void set_feedback(double angle, double velocity, double measured_torque) noexcept;
  void step_motor(double dt, double load_torque = 0) noexcept;

  // Observers.
  std::uint8_t node() const noexcept;
  canopen::Cia402State state() const noexcept;
  canopen::NmtState nmt_state() const noexcept;  // Unknown while booting
  std::uint16_t statusword() const noexcept;
  std::int8_t mode() const noexcept;              // 0x6061
  double angle() const noexcept;
  double velocity() const noexcept;
  double applied_torque() const noexcept;         // last torque(dt)
  bool brake_engaged() const noexcept;            // the holding brake holds the motor (a plant locks it)
  std::int32_t position_counts() const noexcept;
  const SyncRecord& last_sync() const noexcept;
  std::uint32_t emcy_sent() const noexcept;
  std::uint32_t rpdos() const noexcept;           // RPDOs received
  const DriveParams& params() const noexcept;
  // Object dictionary access (as an SDO would; returns the abort code, 0 = ok).
  std::uint32_t read(std::uint16_t index, std::uint8_t sub, std::uint32_t& value) noexcept;
  std::uint32_t write(std::uint16_t index, std::uint8_t sub, std::uint32_t value) noexcept;

  // Fault injection.
  void inject_fault(std::uint16_t emcy_code, bool persistent = false) noexcept;  // persistent: reset does not clear it
  void clear_fault_condition() noexcept;  // a persistent fault can now be reset
  void raise_warning(std::uint16_t emcy_code) noexcept;  // an EMCY (and 0x1001 / 0x1003) without a fault
  void set_power_stage(bool on) noexcept;  // off: fault 0x3220, bit 4 clear, until it is back on and reset
  void reboot(can::Nanos now) noexcept;    // a reset mid-run, as a watchdog would: boot-up after boot_time
  void set_position_error(bool on) noexcept;  // the position seen off the target beyond 0x6065 (a slipping coupling)
  void set_heartbeat(bool on) noexcept;   // stop / resume the heartbeat producer
  void set_boots(bool boots) noexcept;    // false: never sends boot-up after a reset
  void set_silent(bool silent) noexcept;  // ignores every frame, sends nothing
  void refuse_mode(std::int8_t mode) noexcept;        // 0x6060 writes of it abort 0x06090030
  void set_mode_display_stuck(bool stuck) noexcept;   // accepts 0x6060 but 0x6061 keeps the old mode
  void set_sdo_delay(can::Nanos delay) noexcept;      // answers SDO requests late
  // SDO access to index:sub aborts with `code` (0 clears); `writes_only`: reads still work.
  void inject_sdo_abort(std::uint16_t index, std::uint8_t sub, std::uint32_t code, bool writes_only = false) noexcept;
  void set_mapping_read_only(bool ro) noexcept;       // PDO mapping objects refuse writes (0x06010002)
  void force_status_bits(std::uint16_t set, std::uint16_t clear) noexcept;  // e.g. bit 13 set, bit 12 clear
  void set_short_tpdo(bool on) noexcept;              // sends its TPDO one byte short
  // Homing going wrong (the master must cope): the switches never turn on; bit
  // 12 never set (the motion ends, target reached only); a homing error (bit
  // 13) `after` seconds into the homing; completion at once, where it stands.
  void set_homing_no_switch(bool on) noexcept;
  void set_homing_no_bit12(bool on) noexcept;
  void set_homing_error_after(double seconds) noexcept;  // < 0: never
  void set_homing_instant(bool on) noexcept;

  // Homing observers: referenced (bit 12 in mode 6), the bus time it last
  // completed, and the motor angle it latched as the home position.
  bool homed() const noexcept;
  can::Nanos homed_at() const noexcept;
  double home_angle() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> p_;
};

}  // namespace lindelta::sim
