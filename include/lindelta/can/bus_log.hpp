// An optional log of every frame a bus sends and receives, written in
// candump's log format "(seconds.micros) iface ID#DATA" so can-utils
// (canplayer, log2asc, ...) read it. LoggedBus wraps any Bus: on the cycle
// path it only copies the frame into a preallocated lock-free ring (one
// producer: the thread using the bus; one consumer: whoever calls flush, e.g.
// a logger thread or the main loop between cycles). A full ring drops frames
// and counts them; it never blocks the cycle.
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

#include "lindelta/can/bus.hpp"

namespace lindelta::can {

// Formats one candump log line (with '\n') into buf; returns its length, or 0 if
// `size` is too small (96 bytes always suffice).
std::size_t format_candump(const Frame& f, Nanos time, const char* iface, char* buf,
                           std::size_t size) noexcept;

// Parses one candump log line; false if it is not one. Sets f.timestamp.
bool parse_candump(const char* line, Frame& f) noexcept;

class LoggedBus final : public Bus {
 public:
  // `capacity` frames are preallocated (rounded up to a power of two). With
  // `wall_clock`, lines carry CLOCK_REALTIME (like candump; received frames keep
  // their kernel timestamp); otherwise the inner bus's clock (deterministic for
  // the in-process bus).
  // Lines name `iface` (default: the inner bus's name).
  explicit LoggedBus(Bus& inner, std::size_t capacity = 1u << 14, bool wall_clock = true, const char* iface = nullptr);
  SendStatus send(const Frame& f) noexcept override;
  RecvStatus receive(Frame& out, Nanos timeout) noexcept override;
  Nanos now() const noexcept override { return inner_.now(); }
  const char* name() const noexcept override { return inner_.name(); }

  void enable(bool on) noexcept { enabled_.store(on, std::memory_order_relaxed); }
  // Writes all queued frames to `out` (then fflush, unless `sync` is false:
  // stdio's buffer then decides when the file sees them); returns how many.
  // Not for the cycle thread's critical section (it formats and does I/O).
  std::size_t flush(std::FILE* out, bool sync = true) noexcept;
  std::size_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  std::size_t queued() const noexcept {  // frames not flushed yet
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }
  std::size_t capacity() const noexcept { return ring_.size(); }

 private:
  struct Entry { Frame f; Nanos t; };
  void record(const Frame& f) noexcept;
  Bus& inner_;
  bool wall_clock_;
  std::string iface_;
  std::vector<Entry> ring_;
  std::size_t mask_;
  std::atomic<std::size_t> head_{0}, tail_{0};
  std::atomic<std::size_t> dropped_{0};
  std::atomic<bool> enabled_{true};
};

}  // namespace lindelta::can
