// Internal: configuring one drive, as named steps in the order the master
// runs them (docs/canopen.md). Each step returns false if the node rebooted
// meanwhile (everything written is gone: the master starts the drive again),
// and throws BringUpError for anything else that stops the bring-up.
#pragma once
#include <cstdint>
#include <string>

#include "lindelta/canopen/master.hpp"
#include "lindelta/canopen/pdo.hpp"

namespace lindelta::canopen {

class DriveSetup {
 public:
  DriveSetup(Master& m, DriveProxy& d);
  // Every step; false: the node rebooted.
  bool run();

  bool check_device_type();
  bool check_identity();
  bool clear_faults();
  bool check_supported_mode();
  bool check_rated_torque();
  bool set_max_torque();
  bool silence_pdos();
  bool map_pdos();
  bool set_interpolation_period();
  bool set_cycle_period();
  bool set_heartbeats();
  bool set_quick_stop();
  bool set_mode();
  bool read_feedback();

 private:
  using Transfer = Master::Transfer;
  bool map_pdo(bool rx, int k, const PdoMapping& m, std::uint32_t cob_id);
  // SDO within the bring-up: false if the node rebooted; a failure throws BringUpError(SdoFailed).
  bool read(std::uint16_t index, std::uint8_t sub, std::uint32_t& value);
  // As read, but the drive's abort code comes back in `abort` (0: done).
  bool try_read(std::uint16_t index, std::uint8_t sub, std::uint32_t& value, std::uint32_t& abort);
  bool write(std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes);
  // As write, but the drive's abort code comes back in `abort` (0: done) instead of throwing.
  bool try_write(std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes, std::uint32_t& abort);
  void pause(can::Nanos t);  // frames handled meanwhile; throws BringUpError if cancelled or the bus fails
  [[noreturn]] void aborted(std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes,
                            std::uint32_t abort) const;
  [[noreturn]] void fail(BringUpFailure f, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                         const std::string& text) const;

  Master& m_;
  DriveProxy& d_;
  const AxisConfig& ax_;
  int n_;
};

}  // namespace lindelta::canopen
