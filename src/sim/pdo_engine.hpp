// The drive's process data (CiA 301 §7.2.2): the rules for changing PDO
// communication and mapping objects (0x1400-0x1BFF), RPDOs stored and applied
// (synchronous ones at the next SYNC, asynchronous ones at once), the
// synchronous TPDOs due at a SYNC, and the event-driven ones (types 254, 255)
// due when their data changes or their event timer runs out, packed from the
// dictionary.
#pragma once
#include <array>
#include <cstdint>

#include "lindelta/can/frame.hpp"
#include "object_dictionary.hpp"

namespace lindelta::sim::detail {

// Where an RPDO's mapped values go (the drive acts on some, e.g. the controlword).
class PdoSink {
 public:
  virtual void rpdo_value(Entry& e, const std::uint8_t* data, int bytes) noexcept = 0;

 protected:
  ~PdoSink() = default;
};

class PdoEngine {
 public:
  explicit PdoEngine(ObjectDictionary& od) noexcept : od_(od) {}

  static bool is_pdo_object(std::uint16_t index) noexcept { return index >= 0x1400 && index < 0x1C00; }
  // A transmission type this drive supports (CiA 301: RPDO 0-240 synchronous,
  // 254-255 event-driven, 241-253 reserved; TPDO 252-253, RTR-only, not supported).
  // May `value` be written to PDO object index:sub now? 0 or the abort code.
  // Writes that pass are stored by the caller, except a mapping count, which
  // is checked in place and stored here.
  std::uint32_t write(Entry& e, std::uint32_t value, bool mapping_read_only, bool& stored) noexcept;

  int rpdo_of(std::uint32_t cob_id) const noexcept;  // 0..3 for a valid RPDO's COB-ID, else -1
  // An RPDO frame: false if shorter than its mapping (not processed).
  bool receive(int k, const can::Frame& f, PdoSink& sink) noexcept;
  // At SYNC: applies the synchronous RPDOs received since the last; true if any.
  bool latch(PdoSink& sink) noexcept;
  // At SYNC: the synchronous TPDOs now due, packed; returns how many.
  std::size_t due_tpdos(std::array<can::Frame, 4>& out) noexcept;
  // Event-driven TPDOs now due: data changed since the last one sent (and the
  // inhibit time 0x18xx:03, in 100 µs, passed), or the event timer 0x18xx:05
  // [ms, 0 = none] ran out. The first is sent at once.
  std::size_t event_tpdos(can::Nanos now, std::array<can::Frame, 4>& out) noexcept;
  void reset() noexcept;

 private:
  std::uint32_t check_mapping(std::uint16_t map_index, std::uint8_t count) const noexcept;
  void apply(int k, PdoSink& sink) noexcept;
  can::Frame pack_tpdo(int k, std::uint32_t cob_id) const noexcept;

  ObjectDictionary& od_;
  struct Rx {
    bool fresh = false;
    std::array<std::uint8_t, 8> data{};
  };
  std::array<Rx, 4> rx_{};
  std::array<std::uint32_t, 4> tx_count_{};
  struct Event {
    bool sent = false;
    can::Frame last;
    can::Nanos at{0};
  };
  std::array<Event, 4> event_{};
};

}  // namespace lindelta::sim::detail
