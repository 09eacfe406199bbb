// A SocketCAN raw socket as a Bus: receive filters, error frames enabled (decode
// them with decode_error), kernel receive timestamps (SO_TIMESTAMPNS, realtime
// clock) in Frame::timestamp, and a full transmit queue (ENOBUFS) reported as
// SendStatus::BufferFull instead of failing. Opening throws with the interface
// name and the system error.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "lindelta/can/bus.hpp"

namespace lindelta::can {

struct Filter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;  // 0: accept everything
};

class SocketCanBus final : public Bus {
 public:
  // Throws std::runtime_error naming the interface if it cannot be opened.
  explicit SocketCanBus(const std::string& interface, const std::vector<Filter>& filters = {},
                        bool receive_own = false);
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  SendStatus send(const Frame& f) noexcept override;
  RecvStatus receive(Frame& out, Nanos timeout) noexcept override;
  Nanos now() const noexcept override;
  const char* name() const noexcept override { return name_; }
  int fd() const noexcept { return fd_; }
  int last_errno() const noexcept { return last_errno_; }

 private:
  int fd_ = -1;
  int last_errno_ = 0;
  char name_[17] = {};
};

}  // namespace lindelta::can
