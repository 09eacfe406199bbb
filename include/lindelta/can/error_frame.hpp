// Decoding of SocketCAN error frames (linux/can/error.h) into the conditions a
// CANopen master acts on: bus-off, error passive/warning, no ACK (nobody else
// on the bus, or a missing terminator), controller buffer overflows.
#pragma once
#include <cstdint>

#include "lindelta/can/frame.hpp"

namespace lindelta::can {

struct BusErrors {
  bool tx_timeout = false;      // the controller could not send in time
  bool lost_arbitration = false;
  bool rx_overflow = false;     // controller receive buffer overflow
  bool tx_overflow = false;     // controller transmit buffer overflow
  bool warning = false;         // error counters reached the warning level (96)
  bool error_passive = false;   // error counters reached 128
  bool back_to_active = false;  // error active again
  bool protocol = false;        // bit/form/stuff error on the wire
  bool transceiver = false;
  bool no_ack = false;          // nobody acknowledged our frame
  bool bus_off = false;         // the controller left the bus
  bool bus_error = false;
  bool restarted = false;       // controller restarted after bus-off
  std::uint8_t tx_error_count = 0;  // from data[6] when reported
  std::uint8_t rx_error_count = 0;  // from data[7] when reported
  bool any() const noexcept {
    return tx_timeout || lost_arbitration || rx_overflow || tx_overflow || warning ||
           error_passive || protocol || transceiver || no_ack || bus_off || bus_error;
  }
};

// Decodes an error frame; a frame without `error` decodes to no condition.
BusErrors decode_error(const Frame& f) noexcept;

// A fixed description of the most severe condition ("bus-off", "no ACK", ...).
const char* describe(const BusErrors& e) noexcept;

}  // namespace lindelta::can
