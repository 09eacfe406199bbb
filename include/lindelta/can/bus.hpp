// The bus interface every CAN user in lindelta talks to: send a frame, receive
// one with a timeout, or poll without waiting. Implementations: SocketCanBus
// (a raw kernel socket) and InProcBus endpoints (deterministic, for tests and
// the simulated robot). All calls are noexcept and allocation-free, so they
// can sit on the control cycle; failures come back as a status.
#pragma once
#include "lindelta/can/frame.hpp"

namespace lindelta::can {

enum class SendStatus : std::uint8_t {
  Ok = 0,
  BufferFull,  // transmit queue full (ENOBUFS / EAGAIN): retry later, not fatal
  Error,       // the interface is down or the frame was rejected
};

enum class RecvStatus : std::uint8_t {
  Ok = 0,
  Timeout,  // nothing arrived within the timeout (or nothing queued, for poll)
  Error,    // the interface failed
};

constexpr const char* to_string(SendStatus s) noexcept {
  switch (s) {
    case SendStatus::Ok: return "ok";
    case SendStatus::BufferFull: return "transmit buffer full";
    case SendStatus::Error: return "send error";
  }
  return "unknown";
}

class Bus {
 public:
  virtual ~Bus() = default;
  virtual SendStatus send(const Frame& f) noexcept = 0;
  // Waits up to `timeout` for a frame (0 = do not wait).
  virtual RecvStatus receive(Frame& out, Nanos timeout) noexcept = 0;
  RecvStatus poll(Frame& out) noexcept { return receive(out, Nanos{0}); }
  // This bus's monotonic clock (CLOCK_MONOTONIC for SocketCAN, the virtual
  // clock for the in-process bus); set-up code measures its timeouts with it.
  virtual Nanos now() const noexcept = 0;
  // Short name for logs ("vcan0", "sim").
  virtual const char* name() const noexcept = 0;
};

}  // namespace lindelta::can
