// Internal: configuring one drive, as named steps in the order the master
// runs them (docs/canopen.md). The steps talk to the drive through a
// SetupLink (the master's blocking SDO transfers) and give back what the
// master keeps (DriveSetupResult); they never touch the master's or the
// proxy's state. A boot-up of the node meanwhile throws NodeRebooted
// (everything written is gone: the master configures it again); anything
// else that stops the bring-up throws BringUpError.
#pragma once
#include <cstdint>
#include <span>
#include <string>

#include "lindelta/can/bus.hpp"
#include "lindelta/canopen/bring_up_error.hpp"
#include "lindelta/canopen/master_config.hpp"
#include "lindelta/canopen/pdo.hpp"

namespace lindelta::canopen::detail {

struct NodeRebooted {};

// What a drive's set-up needs of the master.
class SetupLink {
 public:
  // One SDO value of 1..4 bytes. The drive's abort code comes back in `abort`
  // (0: done); throws NodeRebooted, or BringUpError for every other failure
  // (Cancelled, SdoFailed: a timeout, a bad answer, the bus).
  virtual std::uint32_t upload(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t& abort) = 0;
  virtual void download(int node, std::uint16_t index, std::uint8_t sub, std::span<const std::uint8_t> data,
                        std::uint32_t& abort) = 0;
  // The error of a transfer the drive aborted, as the master words it.
  virtual SdoError aborted(int node, SdoDirection dir, std::uint16_t index, std::uint8_t sub, std::uint32_t abort,
                           std::span<const std::uint8_t> data = {}) const = 0;
  // Frames are handled meanwhile; throws BringUpError if cancelled or the bus fails.
  virtual void pause(int node, can::Nanos t) = 0;
  virtual can::Nanos now() const = 0;
  // Changes the master must know of at once, even if a later step fails:
  // a 0x1016 entry changed to watch the master (release() puts it back) and a
  // fault reset at bring-up (Master::faults_cleared()).
  virtual void consumer_changed(int node, std::uint8_t sub, std::uint32_t before) = 0;
  virtual void fault_cleared(int node, std::uint16_t error_code) = 0;

 protected:
  ~SetupLink() = default;
};

// What the master keeps of a drive's set-up.
struct DriveSetupResult {
  double rated_torque = 0;           // [N·m] 0x6076
  std::int32_t position_counts = 0;  // 0x6064 at the end of the set-up
  std::uint16_t statusword = 0;
  bool referenced = false;           // incremental encoder: statusword bit 12 (and not 13) in homing mode
};

class DriveSetup {
 public:
  DriveSetup(SetupLink& link, const MasterConfig& cfg, const AxisConfig& axis, double period);
  // Every step, in order.
  DriveSetupResult run();

 private:
  void check_device_type();
  void check_identity();
  void clear_faults();
  void check_supported_mode();
  void check_rated_torque();
  void set_max_torque();
  void silence_pdos();
  void map_pdos();
  void map_pdo(bool rx, int k, const PdoMapping& m, std::uint32_t cob_id);
  void set_interpolation_period();
  void set_cycle_period();
  void set_heartbeats();
  void set_quick_stop();
  void probe_reference();
  void set_mode();
  void read_feedback();

  std::uint32_t read(std::uint16_t index, std::uint8_t sub);  // an abort throws BringUpError(SdoFailed)
  std::uint32_t try_read(std::uint16_t index, std::uint8_t sub, std::uint32_t& abort);
  void write(std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes);
  std::uint32_t try_write(std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes);  // the abort code
  [[noreturn]] void aborted(std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes,
                            std::uint32_t abort) const;
  [[noreturn]] void fail(BringUpFailure f, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                         const std::string& text) const;

  SetupLink& link_;
  const MasterConfig& cfg_;
  const AxisConfig& ax_;
  double period_;
  int n_;
  DriveSetupResult r_;
};

}  // namespace lindelta::canopen::detail
