// The master's view of one CiA 402 drive, used every cycle: decoded feedback
// in SI units (slider metres, N·m), the power state, non-blocking requests
// (enable, disable, quick stop, fault reset) that advance one controlword step
// per cycle, setpoints for CSP (target position + torque offset) or CST
// (target torque), and health flags with a readable reason. Everything here is
// noexcept and allocation-free; the Master owns the proxies and feeds them.
#pragma once
#include <cstdint>

#include "lindelta/can/frame.hpp"
#include "lindelta/canopen/cia402.hpp"
#include "lindelta/canopen/emcy.hpp"
#include "lindelta/canopen/objects.hpp"
#include "lindelta/canopen/units.hpp"
#include "lindelta/canopen/drive_mode.hpp"
#include "lindelta/canopen/homing.hpp"
#include "lindelta/canopen/homing_config.hpp"
#include "lindelta/canopen/sdo_script.hpp"

namespace lindelta::canopen {

struct Feedback {
  std::uint16_t statusword = 0;
  Cia402State state = Cia402State::Unknown;
  double position = 0;  // slider [m]
  double velocity = 0;  // slider [m/s]: 0x606C if mapped, else from successive positions
  double torque = 0;    // motor [N·m], sign of +d
  std::int32_t position_counts = 0;
  std::int16_t torque_permille = 0;
  bool fresh = false;   // a TPDO arrived during the last read()
  std::uint32_t tpdos = 0;  // TPDOs received since start
};

// Live conditions and latched events (the latter clear with clear_events() or a
// successful fault reset).
struct Health {
  bool fault = false;            // live: Fault or Fault reaction active
  bool heartbeat_lost = false;   // live: no heartbeat within the consumer time
  bool following_error = false;  // live: statusword bit 13 while enabled in CSP
  bool not_following = false;    // live: bit 12 clear for several cycles while enabled
  bool pdo_timeout = false;      // live: no TPDO for several cycles
  bool emcy = false;             // latched: an EMCY that stops the run (MasterConfig::emcy)
  bool rebooted = false;         // latched: boot-up or a non-operational heartbeat while running ...
  bool boot_up = false;          // ... and it was a boot-up (not in ok(): says which of the two)
  bool malformed = false;        // latched: a frame from this node with the wrong length
  bool reset_failed = false;     // latched: fault reset did not clear the fault
  bool position_jump = false;    // latched: the position jumped between two TPDOs faster than physics allows
  bool reference_lost = false;   // latched: an incremental encoder lost its count (reboot, power stage, encoder EMCY, jump)
  bool emcy_warning = false;     // latched until an EMCY error reset (0x0000): a warning EMCY (not in ok())
  bool ok() const noexcept {
    return !(fault || heartbeat_lost || following_error || not_following || pdo_timeout || emcy ||
             rebooted || malformed || reset_failed || position_jump || reference_lost);
  }
};

class Master;

class DriveProxy {
 public:
  int node() const noexcept { return node_; }
  const Feedback& feedback() const noexcept { return fb_; }
  Cia402State state() const noexcept { return fb_.state; }
  bool enabled() const noexcept { return fb_.state == Cia402State::OperationEnabled; }
  const Health& health() const noexcept { return health_; }
  bool healthy() const noexcept { return health_.ok(); }
  // Why the drive is not healthy (first cause, "node N: ..."), "" if healthy.
  const char* reason() const noexcept { return reason_; }
  const Emcy& last_emcy() const noexcept { return emcy_; }
  NmtState nmt_state() const noexcept { return nmt_; }

  // Where the slider is (docs/homing.md). Referenced: an absolute encoder, or an
  // incremental one homed (or found homed at bring-up, statusword bit 12 in
  // mode 6) and not lost since: by a boot-up, a power stage that lost its
  // supply, an encoder EMCY (0x73xx) or a jump of the position.
  EncoderKind encoder() const noexcept { return encoder_; }
  bool referenced() const noexcept { return referenced_; }
  // Why an incremental axis is not referenced ("never homed since bring-up",
  // "lost: the drive rebooted (boot-up)"), "" while it is. Its loss is the
  // reason() ("node 2 reference lost: ..."), also after the drive's silence
  // was the reason first (a reboot: no TPDO, then the boot-up).
  const char* reference_note() const noexcept { return ref_note_; }
  const HomingStatus& homing() const noexcept { return homing_; }
  // The mode 0x6061 last confirmed (the run's, or 6 while homing).
  std::int8_t mode_shown() const noexcept { return mode_shown_; }

  // The goal: each write() sends the next controlword toward it (next_controlword:
  // in Fault every goal sends 0x0000, so no goal re-enables a faulted drive).
  void set_goal(Cia402Goal g) noexcept { goal_ = g; }
  void request_enable() noexcept { goal_ = Cia402Goal::Enabled; }
  void request_disable() noexcept { goal_ = Cia402Goal::Shutdown; }              // Ready to switch on
  void request_disable_voltage() noexcept { goal_ = Cia402Goal::DisableVoltage; }  // Switch on disabled
  void request_quick_stop() noexcept { goal_ = Cia402Goal::QuickStop; }
  // Bit 7 is sent clear for one cycle, then set until the fault is gone (or the
  // fault reset timeout: health().reset_failed). Clears latched events. The goal
  // becomes DisableVoltage: re-enable explicitly. A fault seen while no reset
  // runs also sets DisableVoltage, so a caller that stops setting goals never
  // re-enables a drive after its fault is reset.
  void request_fault_reset() noexcept;
  Cia402Goal goal() const noexcept { return goal_; }
  bool fault_reset_pending() const noexcept { return reset_phase_ != 0; }
  void clear_events() noexcept;

  // Setpoints, taken while enabled; until then CSP tracks the actual position and
  // torques are 0 so enabling never jumps. Torques are clamped to the axis's
  // max_torque. False (setpoint unchanged) for a non-finite value or the wrong mode.
  bool set_position(double d, double torque_offset_nm = 0) noexcept;  // CSP
  bool set_torque(double nm) noexcept;                                // CST

  // What the last write() sent.
  std::uint16_t controlword() const noexcept { return cw_; }
  std::int32_t target_counts() const noexcept { return target_counts_; }
  std::int16_t torque_permille() const noexcept { return torque_cmd_; }  // 0x60B2 (CSP) or 0x6071 (CST)
  const AxisScaling& scaling() const noexcept { return scale_; }
  DriveMode mode() const noexcept { return mode_; }

 private:
  friend class Master;
  void on_tpdo1(const can::Frame& f, double period) noexcept;
  void lose_reference(const char* why) noexcept;
  void on_tpdo2(const can::Frame& f) noexcept;
  void on_emcy(const Emcy& e, bool stops) noexcept;
  void check(can::Nanos now, bool running) noexcept;
  can::Frame make_rpdo(double cycle_period, can::Nanos now) noexcept;

  int node_ = 0;
  DriveMode mode_ = DriveMode::Csp;
  AxisScaling scale_;
  double max_torque_ = 0;
  bool velocity_pdo_ = false;
  int not_following_limit_ = 3, pdo_timeout_limit_ = 3;
  can::Nanos hb_timeout_{0}, reset_timeout_{0};

  Feedback fb_;
  Health health_;
  Emcy emcy_;
  NmtState nmt_ = NmtState::Unknown;
  bool booted_ = false;
  std::uint32_t boots_ = 0;  // boot-up messages seen
  can::Nanos last_hb_{0};
  Cia402Goal goal_ = Cia402Goal::DisableVoltage;
  int reset_phase_ = 0;  // 0 none, 1 send bit 7 clear, 2 send the edge, 3 hold bit 7 until the fault is gone
  can::Nanos reset_deadline_{0};
  int syncs_since_tpdo_ = 0;
  int not_following_cycles_ = 0;
  bool have_position_ = false;
  double user_position_ = 0, user_offset_ = 0, user_torque_ = 0;
  std::uint16_t cw_ = 0;
  std::int32_t target_counts_ = 0;
  std::int16_t torque_cmd_ = 0;
  char reason_[160] = {};
  bool silence_reason_ = false;  // reason_ is a lost heartbeat or TPDO (a later reference loss replaces it)
  // Reference and homing.
  EncoderKind encoder_ = EncoderKind::Absolute;
  bool referenced_ = true;
  char ref_note_[120] = {};
  double jump_counts_ = 0;  // per SYNC period, 0: unchecked
  std::uint16_t cw_bits_ = 0;  // bit 4 in homing mode, ORed into Enable operation
  bool homing_start_ = false;  // requested: raise bit 4 once Ready and enabled
  bool homing_restore_ = false;  // the run's mode is due once the power is off
  int homing_tpdos_ = 0;  // TPDOs since the edge
  std::uint16_t homing_before_ = 0;  // statusword at the edge
  std::int8_t mode_shown_ = 0;
  HomingStatus homing_;
  SdoScript script_;
};

}  // namespace lindelta::canopen
