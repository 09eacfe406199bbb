// SDO transfers while the cycle runs: per drive a short script of expedited
// steps (write; write and read back; read until a value shows; read), run on
// top of one SdoClient (a non-blocking state machine) by the master's read()
// and write(), one request on the bus at a time for all drives and paced to
// the bus time the cycle leaves free (Master: sdo_gap()). Nothing here waits,
// allocates or throws: a step that fails ends the script with what failed.
#pragma once
#include <array>
#include <cstdint>

#include "lindelta/can/bus.hpp"
#include "lindelta/canopen/sdo_client.hpp"

namespace lindelta::canopen {

struct SdoStep {
  enum class Kind : std::uint8_t {
    Write,   // download the value
    Verify,  // download it, then upload: it must read back the same
    Await,   // upload until it shows the value (mode display after a mode write), for `patience`
    Read,    // upload; the value is kept (SdoScript::value)
  };
  Kind kind = Kind::Write;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t bytes = 0;  // 1, 2 or 4
  std::uint32_t value = 0;
  double patience = 0;     // [s] Await
};

enum class SdoScriptState : std::uint8_t { Idle, Running, Done, Failed };

enum class SdoScriptFailure : std::uint8_t {
  None,
  Aborted,    // the drive aborted the transfer (abort_code())
  Timeout,    // no answer within the SDO timeout
  Mismatch,   // Verify: read back another value (got())
  NotShown,   // Await: the value did not show within its patience (got(): the last one read)
  Cancelled,  // cancel()
};
const char* to_string(SdoScriptFailure f) noexcept;

class SdoScript {
 public:
  static constexpr int capacity = 12;

  // Building (between cycles or in one): false once full.
  void clear() noexcept;
  bool add(const SdoStep& step) noexcept;
  bool write(std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes, bool verify = false) noexcept {
    return add({verify ? SdoStep::Kind::Verify : SdoStep::Kind::Write, index, sub, static_cast<std::uint8_t>(bytes), value, 0});
  }
  bool await(std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes, double patience) noexcept {
    return add({SdoStep::Kind::Await, index, sub, static_cast<std::uint8_t>(bytes), value, patience});
  }
  bool read(std::uint16_t index, std::uint8_t sub, int bytes) noexcept {
    return add({SdoStep::Kind::Read, index, sub, static_cast<std::uint8_t>(bytes), 0, 0});
  }
  void start() noexcept;   // Running from the first step (Done at once if empty)
  void cancel() noexcept;  // Failed (Cancelled) unless already over; a transfer in flight is abandoned

  SdoScriptState state() const noexcept { return state_; }
  bool running() const noexcept { return state_ == SdoScriptState::Running; }
  bool done() const noexcept { return state_ == SdoScriptState::Done; }
  bool failed() const noexcept { return state_ == SdoScriptState::Failed; }
  SdoScriptFailure failure() const noexcept { return failure_; }
  const SdoStep& failed_step() const noexcept { return steps_[static_cast<std::size_t>(next_ < count_ ? next_ : 0)]; }
  std::uint32_t abort_code() const noexcept { return abort_; }
  std::uint32_t got() const noexcept { return got_; }  // the value read at a Mismatch / NotShown
  std::uint32_t value(int step) const noexcept { return values_[static_cast<std::size_t>(step)]; }
  int steps() const noexcept { return count_; }
  int steps_done() const noexcept { return next_; }

  // The engine's side (Master). wants_bus: a request may be started now;
  // request() starts it on `client` (idle, with this drive's node set).
  bool wants_bus(can::Nanos now) const noexcept;
  bool in_flight() const noexcept { return in_flight_; }
  bool request(SdoClient& client, can::Nanos now, can::Nanos timeout) noexcept;
  // The client's transfer for this script ended (Done, Aborted or TimedOut).
  void on_result(const SdoClient& client, can::Nanos now) noexcept;

 private:
  void fail(SdoScriptFailure f, std::uint32_t abort = 0, std::uint32_t got = 0) noexcept;
  void step_done() noexcept;

  std::array<SdoStep, capacity> steps_{};
  std::array<std::uint32_t, capacity> values_{};
  int count_ = 0, next_ = 0;
  bool reading_back_ = false;  // Verify: the download is done, the upload runs
  bool in_flight_ = false;
  bool await_started_ = false;
  can::Nanos await_deadline_{0}, retry_at_{0};
  SdoScriptState state_ = SdoScriptState::Idle;
  SdoScriptFailure failure_ = SdoScriptFailure::None;
  std::uint32_t abort_ = 0, got_ = 0;
};

}  // namespace lindelta::canopen
