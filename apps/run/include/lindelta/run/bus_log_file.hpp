// `lindelta_ctrl run --bus-log FILE`: every frame the master sends and
// receives, in candump's log format, on SocketCAN and on the simulated bus
// alike. The master talks through bus(), a can::LoggedBus: the cycle only
// copies each frame into a ring preallocated here (no allocation, no lock, no
// I/O); a thread of this object formats the ring into the file's buffer every
// 20 ms, and the rest at finish().
#pragma once
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "lindelta/can/bus_log.hpp"

namespace lindelta::run {

class BusLogFile {
 public:
  // Creates (truncates) `path`; throws io::WriteError naming it. Lines carry
  // `iface` and, with `wall_clock`, CLOCK_REALTIME (received frames their kernel
  // timestamp, as candump writes them); otherwise the bus's own clock (the
  // simulated bus's virtual time: the same run gives the same log).
  BusLogFile(can::Bus& inner, const std::string& path, const char* iface, bool wall_clock,
             std::size_t capacity = kDefaultCapacity);
  ~BusLogFile();  // finish()
  BusLogFile(const BusLogFile&) = delete;
  BusLogFile& operator=(const BusLogFile&) = delete;

  can::Bus& bus() noexcept { return log_; }
  // Frames in the ring not written yet, and how many it holds. A run that is
  // not paced (virtual time) waits while the ring is half full instead of
  // losing frames; a paced one never waits (a full ring drops and counts).
  std::size_t backlog() const noexcept { return log_.queued(); }
  std::size_t capacity() const noexcept { return log_.capacity(); }

  // Writes what is left, closes the file, stops the thread; idempotent. Frames
  // sent or received later are not logged.
  void finish() noexcept;

  const std::string& path() const noexcept { return path_; }
  std::uint64_t frames_written() const noexcept { return written_.load(std::memory_order_relaxed); }
  std::size_t dropped() const noexcept { return log_.dropped(); }  // the ring was full
  bool failed() const noexcept { return failed_.load(std::memory_order_acquire); }
  const std::string& error() const noexcept { return error_; }  // after finish(): "out/bus.log: No space left on device"

  // 9 s of three drives at 1 kHz (7 frames a cycle), about 2.4 MB.
  static constexpr std::size_t kDefaultCapacity = 1u << 16;

 private:
  void drain() noexcept;
  can::LoggedBus log_;
  std::string path_, error_;
  std::vector<char> buffer_;  // the file's stdio buffer
  std::FILE* file_ = nullptr;
  std::atomic<std::uint64_t> written_{0};
  std::atomic<bool> failed_{false}, stop_{false};
  bool finished_ = false;
  std::thread thread_;
};

}  // namespace lindelta::run
