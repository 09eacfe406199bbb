// `lindelta_ctrl run --bus-log FILE`: every frame the master sends and
// receives, in candump's log format, on SocketCAN and on the simulated bus
// alike. The master talks through bus(), a can::LoggedBus: the cycle only
// copies each frame into a ring preallocated here (no allocation, no lock, no
// I/O); a thread of this object formats the ring into the file's buffer every
// 20 ms, and the rest at finish().
//
// The cycle never waits on the file: FILE must be a regular file or a
// character device (a FIFO is refused when it is opened, io/file_kind.hpp);
// a writer that has been stuck in one write for more than kStall (a file
// system that hangs) counts as stalled, and then backlog() no longer holds up
// an unpaced run (the ring fills and drops, counted). finish() waits at most
// kFinishDeadline for the writer and then gives up on the file, saying so.
#pragma once
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "lindelta/can/bus_log.hpp"

namespace lindelta::run {

class BusLogFile {
 public:
  // Creates (truncates) `path`; throws io::WriteError naming it (also for a
  // FIFO or a folder). Lines carry `iface` and, with `wall_clock`,
  // CLOCK_REALTIME (received frames their kernel timestamp, as candump writes
  // them); otherwise the bus's own clock (the simulated bus's virtual time:
  // the same run gives the same log).
  BusLogFile(can::Bus& inner, const std::string& path, const char* iface, bool wall_clock,
             std::size_t capacity = kDefaultCapacity);
  // The same into an open descriptor it takes over (`name` for messages).
  BusLogFile(can::Bus& inner, int fd, const std::string& name, const char* iface, bool wall_clock,
             std::size_t capacity = kDefaultCapacity);
  ~BusLogFile();  // finish()
  BusLogFile(const BusLogFile&) = delete;
  BusLogFile& operator=(const BusLogFile&) = delete;

  can::Bus& bus() noexcept;
  // Frames in the ring not written yet (0 once the writer is stalled), and how
  // many it holds. A run that is not paced (virtual time) waits while the ring
  // is half full instead of losing frames; a paced one never waits (a full
  // ring drops and counts).
  std::size_t backlog() const noexcept;
  std::size_t capacity() const noexcept;

  // Writes what is left, closes the file, stops the thread; idempotent; at
  // most kFinishDeadline. Frames sent or received later are not logged.
  void finish() noexcept;

  const std::string& path() const noexcept { return path_; }
  std::uint64_t frames_written() const noexcept;
  std::size_t dropped() const noexcept;  // the ring was full
  bool failed() const noexcept;
  std::string error() const;  // after finish(): "out/bus.log: No space left on device"
  bool stalled() const noexcept;  // the writer has been stuck in a write for more than kStall

  // 9 s of three drives at 1 kHz (7 frames a cycle), about 2.4 MB.
  static constexpr std::size_t kDefaultCapacity = 1u << 16;
  static constexpr std::chrono::milliseconds kStall{1000};
  static constexpr std::chrono::milliseconds kFinishDeadline{5000};

  struct Shared;  // what the writer thread uses; it outlives this object if the file hangs

 private:
  std::shared_ptr<Shared> sh_;
  std::string path_;
  bool finished_ = false;
  std::thread thread_;
};

}  // namespace lindelta::run
