// The SDO client as a non-blocking state machine (CiA 301 §7.2.4): expedited
// and segmented upload and download with the toggle bit, a per-transfer
// timeout, and aborts in both directions. It never touches the bus itself:
// the caller sends `request()` whenever `has_request()` says so (and may
// retry after SendStatus::BufferFull, nothing is lost), feeds every frame
// from COB-ID 0x580+node into on_frame(), and calls on_time() to let a
// timeout fire. Fixed-size buffer; nothing allocates or throws.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "lindelta/can/frame.hpp"

namespace lindelta::canopen {

enum class SdoState : std::uint8_t {
  Idle,      // nothing started
  Busy,      // a transfer is running
  Done,      // finished; data() holds an upload's value
  Aborted,   // the server aborted (abort_code() says why) or we aborted a bad answer
  TimedOut,  // no answer within the timeout (we sent an abort 0x05040000)
};
const char* to_string(SdoState s) noexcept;

class SdoClient {
 public:
  static constexpr std::size_t capacity = 256;  // largest value transferred

  explicit SdoClient(std::uint8_t node = 1) noexcept : node_(node) {}
  void set_node(std::uint8_t node) noexcept { node_ = node; }
  std::uint8_t node() const noexcept { return node_; }

  // Start a transfer; false if one is Busy or the data is too long.
  bool start_upload(std::uint16_t index, std::uint8_t sub, can::Nanos now, can::Nanos timeout) noexcept;
  bool start_download(std::uint16_t index, std::uint8_t sub, std::span<const std::uint8_t> data,
                      can::Nanos now, can::Nanos timeout) noexcept;

  // The frame to send next (one per step of the protocol).
  bool has_request() const noexcept { return pending_; }
  const can::Frame& request() const noexcept { return out_; }
  void request_sent() noexcept { pending_ = false; }

  // A frame from the server (COB-ID 0x580 + node); other ids are ignored.
  void on_frame(const can::Frame& f, can::Nanos now) noexcept;
  void on_time(can::Nanos now) noexcept;
  // Abandon a running transfer (sends an abort with `code`).
  void abort(std::uint32_t code) noexcept;

  SdoState state() const noexcept { return state_; }
  std::uint32_t abort_code() const noexcept { return abort_code_; }
  bool aborted_by_server() const noexcept { return server_abort_; }
  std::span<const std::uint8_t> data() const noexcept { return {buf_.data(), len_}; }
  std::uint16_t index() const noexcept { return index_; }
  std::uint8_t subindex() const noexcept { return sub_; }

 private:
  enum class Op : std::uint8_t { None, Upload, Download };
  void begin(Op op, std::uint16_t index, std::uint8_t sub, can::Nanos now, can::Nanos timeout) noexcept;
  void send_abort(std::uint32_t code) noexcept;
  void fail(std::uint32_t code, bool by_server) noexcept;
  void next_download_segment() noexcept;
  void prepare(std::uint8_t cs, std::size_t n_bytes, const std::uint8_t* bytes, bool with_mux) noexcept;

  std::uint8_t node_;
  Op op_ = Op::None;
  SdoState state_ = SdoState::Idle;
  std::uint16_t index_ = 0;
  std::uint8_t sub_ = 0;
  bool toggle_ = false;
  bool pending_ = false;
  bool server_abort_ = false;
  std::uint32_t abort_code_ = 0;
  std::size_t len_ = 0, pos_ = 0, expected_ = 0;
  bool size_known_ = false;
  can::Nanos deadline_{0}, timeout_{0};
  can::Frame out_{};
  std::array<std::uint8_t, capacity> buf_{};
};

}  // namespace lindelta::canopen
