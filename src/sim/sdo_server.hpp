// The simulated drive's SDO server (CiA 301 §7.2.4): expedited and segmented
// download and upload, one transfer at a time, aborts with the object
// dictionary's codes. A pure protocol machine: it reads and writes through
// ObjectAccess (where the drive applies its own rules) and hands back the
// answer for the drive to send, at once or late.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>

#include "lindelta/can/frame.hpp"
#include "object_dictionary.hpp"

namespace lindelta::sim::detail {

class ObjectAccess {
 public:
  // 0 or the abort code; `out` is valid until the next write.
  virtual std::uint32_t read_object(std::uint16_t index, std::uint8_t sub, const Entry*& out) noexcept = 0;
  virtual std::uint32_t write_object(std::uint16_t index, std::uint8_t sub, const std::uint8_t* data,
                                     std::size_t n) noexcept = 0;
  // May a segmented download into index:sub begin? (0 or the abort code)
  virtual std::uint32_t may_download(std::uint16_t index, std::uint8_t sub) noexcept = 0;

 protected:
  ~ObjectAccess() = default;
};

class SdoServer {
 public:
  explicit SdoServer(std::uint8_t node) noexcept : node_(node) {}
  // A request (COB-ID 0x600 + node): true with the answer in `out`, false if
  // there is none (an abort from the client, a frame that is not 8 bytes).
  bool on_request(const can::Frame& req, ObjectAccess& od, can::Frame& out) noexcept;
  void reset() noexcept { state_ = State::Idle; }

 private:
  enum class State : std::uint8_t { Idle, Download, Upload };
  can::Frame frame(std::uint8_t b0, std::uint16_t index, std::uint8_t sub) const noexcept;
  can::Frame abort(std::uint16_t index, std::uint8_t sub, std::uint32_t code) noexcept;
  can::Frame download_segment(std::uint8_t b0, const can::Frame& req, ObjectAccess& od) noexcept;
  can::Frame upload_segment(std::uint8_t b0, std::uint16_t index, std::uint8_t sub) noexcept;

  std::uint8_t node_;
  State state_ = State::Idle;
  std::uint16_t index_ = 0;
  std::uint8_t sub_ = 0;
  bool toggle_ = false;
  std::array<std::uint8_t, 32> buf_{};
  std::size_t len_ = 0, pos_ = 0;
};

}  // namespace lindelta::sim::detail
