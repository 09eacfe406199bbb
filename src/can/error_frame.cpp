#include "lindelta/can/error_frame.hpp"

#include <linux/can/error.h>

namespace lindelta::can {

BusErrors decode_error(const Frame& f) noexcept {
  BusErrors e;
  if (!f.error) return e;
  const std::uint32_t c = f.id;
  const auto& d = f.data;
  e.tx_timeout = c & CAN_ERR_TX_TIMEOUT;
  e.lost_arbitration = c & CAN_ERR_LOSTARB;
  if (c & CAN_ERR_CRTL) {
    e.rx_overflow = d[1] & CAN_ERR_CRTL_RX_OVERFLOW;
    e.tx_overflow = d[1] & CAN_ERR_CRTL_TX_OVERFLOW;
    e.warning = d[1] & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING);
    e.error_passive = d[1] & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE);
    e.back_to_active = d[1] & CAN_ERR_CRTL_ACTIVE;
  }
  e.protocol = c & CAN_ERR_PROT;
  e.transceiver = c & CAN_ERR_TRX;
  e.no_ack = c & CAN_ERR_ACK;
  e.bus_off = c & CAN_ERR_BUSOFF;
  e.bus_error = c & CAN_ERR_BUSERROR;
  e.restarted = c & CAN_ERR_RESTARTED;
  if (c & CAN_ERR_CNT) {
    e.tx_error_count = d[6];
    e.rx_error_count = d[7];
  }
  return e;
}

const char* describe(const BusErrors& e) noexcept {
  if (e.bus_off) return "bus-off";
  if (e.no_ack) return "no ACK (no other node on the bus?)";
  if (e.error_passive) return "error passive";
  if (e.tx_overflow) return "controller transmit buffer overflow";
  if (e.rx_overflow) return "controller receive buffer overflow";
  if (e.tx_timeout) return "transmit timeout";
  if (e.protocol) return "protocol violation";
  if (e.transceiver) return "transceiver error";
  if (e.bus_error) return "bus error";
  if (e.warning) return "error warning";
  if (e.lost_arbitration) return "lost arbitration";
  if (e.restarted) return "controller restarted";
  if (e.back_to_active) return "error active again";
  return "no error";
}

}  // namespace lindelta::can
