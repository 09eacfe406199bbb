// A bare CANopen node for tests of what lindelta's simulated drive cannot be
// made to do: an object dictionary of plain values, expedited SDO only,
// boot-up after NMT reset node or communication, and the heartbeat it is told to send.
#pragma once
#include <cstdint>
#include <map>
#include <utility>

#include "lindelta/can/bus.hpp"
#include "lindelta/canopen/objects.hpp"
#include "lindelta/canopen/pdo.hpp"
#include "lindelta/canopen/sdo_abort.hpp"

namespace lindelta::test {

struct ScriptedNode {
  can::Bus& bus;
  std::uint8_t node;
  std::map<std::pair<std::uint16_t, std::uint8_t>, std::uint32_t> od;
  std::map<std::pair<std::uint16_t, std::uint8_t>, std::uint32_t> write_aborts;  // object -> abort code on download
  std::uint32_t writes = 0;

  ScriptedNode(can::Bus& b, std::uint8_t n) : bus(b), node(n) {}

  void process() {
    can::Frame f;
    while (bus.poll(f) == can::RecvStatus::Ok) handle(f);
  }

  void handle(const can::Frame& f) {
    if (f.id == canopen::cob::nmt && f.len == 2 && (f.data[1] == node || f.data[1] == 0) &&
        (f.data[0] == static_cast<std::uint8_t>(canopen::NmtCommand::ResetNode) ||
         f.data[0] == static_cast<std::uint8_t>(canopen::NmtCommand::ResetCommunication)))
      bus.send(can::make_frame(canopen::cob::heartbeat + node, 1, {0x00}));
    if (f.id != canopen::cob::sdo_rx + node || f.len != 8) return;
    const auto index = static_cast<std::uint16_t>(f.data[1] | f.data[2] << 8);
    const std::uint8_t sub = f.data[3];
    can::Frame r = can::make_frame(canopen::cob::sdo_tx + node, 8);
    r.data[1] = f.data[1];
    r.data[2] = f.data[2];
    r.data[3] = sub;
    const auto it = od.find({index, sub});
    const std::uint8_t ccs = f.data[0] >> 5;
    std::uint32_t abort = 0;
    if (it == od.end()) {
      abort = canopen::abort_code::no_object;
    } else if (ccs == 2) {  // upload: always 4 bytes
      r.data[0] = 0x43;
      canopen::put_le(&r.data[4], it->second, 4);
    } else if (ccs == 1 && (f.data[0] & 0x02)) {  // expedited download
      const auto w = write_aborts.find({index, sub});
      if (w != write_aborts.end()) {
        abort = w->second;
      } else {
        const int n = (f.data[0] & 0x01) ? 4 - ((f.data[0] >> 2) & 3) : 4;
        it->second = canopen::get_le(&f.data[4], n);
        ++writes;
        r.data[0] = 0x60;
      }
    } else {
      abort = canopen::abort_code::bad_command;
    }
    if (abort) {
      r.data[0] = 0x80;
      canopen::put_le(&r.data[4], abort, 4);
    }
    bus.send(r);
  }
};

}  // namespace lindelta::test
