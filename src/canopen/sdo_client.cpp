#include "lindelta/canopen/sdo_client.hpp"

#include <cstring>

#include "lindelta/canopen/objects.hpp"
#include "lindelta/canopen/sdo_abort.hpp"

namespace lindelta::canopen {
namespace {
std::uint32_t get_code(const can::Frame& f) noexcept {
  return std::uint32_t(f.data[4]) | std::uint32_t(f.data[5]) << 8 | std::uint32_t(f.data[6]) << 16 |
         std::uint32_t(f.data[7]) << 24;
}
}  // namespace

void SdoClient::prepare(std::uint8_t cs, std::size_t n, const std::uint8_t* bytes, bool with_mux) noexcept {
  out_ = can::make_frame(cob::sdo_rx + node_, 8);
  out_.data[0] = cs;
  if (with_mux) {
    out_.data[1] = static_cast<std::uint8_t>(index_);
    out_.data[2] = static_cast<std::uint8_t>(index_ >> 8);
    out_.data[3] = sub_;
    for (std::size_t i = 0; i < n && i < 4; ++i) out_.data[4 + i] = bytes[i];
  } else {
    for (std::size_t i = 0; i < n && i < 7; ++i) out_.data[1 + i] = bytes[i];
  }
  pending_ = true;
}

void SdoClient::begin(Op op, std::uint16_t index, std::uint8_t sub, can::Nanos now, can::Nanos timeout) noexcept {
  op_ = op;
  state_ = SdoState::Busy;
  index_ = index;
  sub_ = sub;
  toggle_ = false;
  server_abort_ = false;
  abort_code_ = 0;
  len_ = pos_ = expected_ = 0;
  size_known_ = false;
  timeout_ = timeout;
  deadline_ = now + timeout;
}

bool SdoClient::start_upload(std::uint16_t index, std::uint8_t sub, can::Nanos now, can::Nanos timeout) noexcept {
  if (state_ == SdoState::Busy) return false;
  begin(Op::Upload, index, sub, now, timeout);
  prepare(0x40, 0, nullptr, true);
  return true;
}

bool SdoClient::start_download(std::uint16_t index, std::uint8_t sub, std::span<const std::uint8_t> data,
                               can::Nanos now, can::Nanos timeout) noexcept {
  if (state_ == SdoState::Busy || data.size() > capacity || data.empty()) return false;
  begin(Op::Download, index, sub, now, timeout);
  std::memcpy(buf_.data(), data.data(), data.size());
  len_ = expected_ = data.size();
  size_known_ = true;
  if (len_ <= 4) {
    // Expedited: e = 1, s = 1, n = bytes not holding data.
    prepare(static_cast<std::uint8_t>(0x23 | (4 - len_) << 2), len_, buf_.data(), true);
    pos_ = len_;
  } else {
    const std::uint8_t size[4] = {static_cast<std::uint8_t>(len_), static_cast<std::uint8_t>(len_ >> 8), 0, 0};
    prepare(0x21, 4, size, true);
  }
  return true;
}

void SdoClient::send_abort(std::uint32_t code) noexcept {
  const std::uint8_t c[4] = {static_cast<std::uint8_t>(code), static_cast<std::uint8_t>(code >> 8),
                             static_cast<std::uint8_t>(code >> 16), static_cast<std::uint8_t>(code >> 24)};
  prepare(0x80, 4, c, true);
}

void SdoClient::fail(std::uint32_t code, bool by_server) noexcept {
  abort_code_ = code;
  server_abort_ = by_server;
  state_ = SdoState::Aborted;
  op_ = Op::None;
  if (by_server) pending_ = false;  // nothing more to say to the server
  else send_abort(code);
}

void SdoClient::abort(std::uint32_t code) noexcept {
  if (state_ == SdoState::Busy) fail(code, false);
}

void SdoClient::next_download_segment() noexcept {
  const std::size_t n = len_ - pos_ < 7 ? len_ - pos_ : 7;
  const bool last = pos_ + n == len_;
  const std::uint8_t cs = static_cast<std::uint8_t>((toggle_ ? 0x10 : 0) | (7 - n) << 1 | (last ? 1 : 0));
  prepare(cs, n, buf_.data() + pos_, false);
  pos_ += n;
}

void SdoClient::on_frame(const can::Frame& f, can::Nanos now) noexcept {
  if (f.error || f.extended || f.id != cob::sdo_tx + node_ || state_ != SdoState::Busy) return;
  if (f.rtr || f.len != 8) return fail(abort_code::bad_command, false);
  const std::uint8_t b0 = f.data[0];
  const std::uint8_t scs = b0 >> 5;
  const bool mux_ok = f.data[1] == static_cast<std::uint8_t>(index_) &&
                      f.data[2] == static_cast<std::uint8_t>(index_ >> 8) && f.data[3] == sub_;
  if (scs == 4) {  // abort from the server
    if (!mux_ok) return;  // an abort of another transfer
    const std::uint32_t code = get_code(f);
    return fail(code ? code : abort_code::general, true);  // 0 would read as success
  }
  // An initiate response for another object answers an earlier request that was
  // given up (timed out or aborted) and came late: not ours, keep waiting.
  if ((scs == 2 || scs == 3) && !mux_ok) return;
  deadline_ = now + timeout_;
  if (op_ == Op::Download) {
    if (scs == 3) {  // initiate download response
      if (len_ <= 4) {
        state_ = SdoState::Done;
        op_ = Op::None;
        return;
      }
      if (pos_ != 0) return fail(abort_code::bad_command, false);
      toggle_ = false;
      return next_download_segment();
    }
    if (scs == 1) {  // download segment response
      if (len_ <= 4 || pos_ == 0) return fail(abort_code::bad_command, false);
      if (((b0 >> 4) & 1) != (toggle_ ? 1 : 0)) return fail(abort_code::toggle, false);
      if (pos_ == len_) {
        state_ = SdoState::Done;
        op_ = Op::None;
        return;
      }
      toggle_ = !toggle_;
      return next_download_segment();
    }
    return fail(abort_code::bad_command, false);
  }
  // Upload.
  if (scs == 2) {  // initiate upload response
    if (size_known_ || pos_ != 0) return fail(abort_code::bad_command, false);
    const bool expedited = b0 & 0x02, sized = b0 & 0x01;
    if (expedited) {
      const std::size_t n = sized ? 4 - ((b0 >> 2) & 3) : 4;
      std::memcpy(buf_.data(), f.data.data() + 4, n);
      len_ = n;
      state_ = SdoState::Done;
      op_ = Op::None;
      return;
    }
    size_known_ = true;  // from here on: a segmented upload is running
    expected_ = sized ? get_code(f) : 0;
    if (sized && expected_ > capacity) return fail(abort_code::out_of_memory, false);
    if (!sized) expected_ = capacity + 1;  // unknown size: accept up to capacity
    toggle_ = false;
    len_ = 0;
    pos_ = 1;
    return prepare(0x60, 0, nullptr, false);
  }
  if (scs == 0 && size_known_) {  // upload segment response
    if (((b0 >> 4) & 1) != (toggle_ ? 1 : 0)) return fail(abort_code::toggle, false);
    const std::size_t n = 7 - ((b0 >> 1) & 7);
    if (len_ + n > capacity) return fail(abort_code::out_of_memory, false);
    std::memcpy(buf_.data() + len_, f.data.data() + 1, n);
    len_ += n;
    if (b0 & 1) {
      if (expected_ <= capacity && len_ != expected_) return fail(abort_code::length_mismatch, false);
      state_ = SdoState::Done;
      op_ = Op::None;
      return;
    }
    if (expected_ <= capacity && len_ >= expected_) return fail(abort_code::length_mismatch, false);
    toggle_ = !toggle_;
    return prepare(static_cast<std::uint8_t>(0x60 | (toggle_ ? 0x10 : 0)), 0, nullptr, false);
  }
  return fail(abort_code::bad_command, false);
}

void SdoClient::on_time(can::Nanos now) noexcept {
  if (state_ != SdoState::Busy || now < deadline_) return;
  fail(abort_code::timeout, false);
  state_ = SdoState::TimedOut;
}

}  // namespace lindelta::canopen
