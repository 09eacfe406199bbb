// Faults scripted from outside the program (lindelta_simdrives --faults
// FILE.yaml, read by lindelta::load_fault_script): what goes wrong on which
// drive, at a time or a SYNC count, and for how long. Each is made the way it
// happens on a machine:
//   emcy             the drive faults with EMCY `code` (persistent: a reset
//                    cannot clear it while it lasts)
//   warning          EMCY `code` and 0x1001 without a fault
//   following_error  the drive's position is off its target beyond 0x6065 (as
//                    with a slipping coupling): statusword bit 13 and, where the
//                    profile says so, a fault with EMCY 0x8611 after 0x6066
//   heartbeat_stop   its heartbeat producer stops (PDOs go on)
//   silence          it sends and hears nothing
//   short_tpdo       its TPDOs are one byte short
//   power_stage_loss the power stage loses its supply: fault 0x3220, bit 4 clear
//   reboot           it resets as after a watchdog: silent for its boot time,
//                    then a boot-up message, the dictionary at its defaults
// `for` undoes the fault after that many seconds (not for emcy without
// persistent, warning or reboot).
#pragma once
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "lindelta/sim/drive.hpp"

namespace lindelta::sim {

enum class ScriptedFaultKind : std::uint8_t {
  Emcy, Warning, FollowingError, HeartbeatStop, Silence, ShortTpdo, PowerStageLoss, Reboot,
  HomingNoSwitch,  // the home and limit switches never turn on
  HomingNoBit12,   // homing never reports "attained" (statusword bit 12)
  HomingError,     // the next homing fails at once (statusword bit 13)
};
const char* to_string(ScriptedFaultKind k) noexcept;
// From the file's name ("emcy", "following_error", ...); false if unknown.
bool parse_fault_kind(std::string_view name, ScriptedFaultKind& out) noexcept;
// Whether `for` may undo it.
bool undoable(ScriptedFaultKind k, bool persistent) noexcept;

struct ScriptedFault {
  ScriptedFaultKind kind = ScriptedFaultKind::Emcy;
  int node = 0;              // 1..127
  double at = -1;            // [s] after the drives' power-on, or ...
  std::int64_t cycle = -1;   // ... at the drive's n-th SYNC while operational (SyncRecord::count)
  std::uint16_t code = 0;    // emcy, warning
  bool persistent = false;   // emcy
  double duration = 0;       // [s] `for`: undone after this (0: it stays)
  int line = 0;              // in its file, for messages
};

// Applies a script to the drives it names, from the thread that steps them.
// tick() allocates only to word what it reports.
class FaultSchedule {
 public:
  // Throws std::invalid_argument ("FILE:LINE: node: 9 is none of the
  // simulated drives (1, 2, 3)") if a fault names a node none of `drives` has.
  FaultSchedule(std::vector<ScriptedFault> faults, std::span<SimDrive* const> drives,
                const std::string& file = "fault script");
  // Applies what is due at `t` [s since power-on] (bus time `now`), undoes
  // what has lasted its `for`; `report` hears of each ("t=2.500 s node 2: emcy 0x2310").
  void tick(double t, can::Nanos now, const std::function<void(const std::string&)>& report = {});
  bool finished() const noexcept;  // everything applied and undone

 private:
  struct Item {
    ScriptedFault f;
    SimDrive* drive = nullptr;
    bool applied = false, undone = false;
    double applied_at = 0;
  };
  void apply(Item& it, can::Nanos now) noexcept;
  void undo(Item& it) noexcept;
  std::vector<Item> items_;
};

}  // namespace lindelta::sim
