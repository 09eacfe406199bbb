#include "sdo_server.hpp"

#include <cstring>

#include "lindelta/canopen/objects.hpp"
#include "lindelta/canopen/sdo_abort.hpp"

namespace lindelta::sim::detail {

using can::Frame;
using canopen::get_le;
using canopen::put_le;
namespace ac = canopen::abort_code;

Frame SdoServer::frame(std::uint8_t b0, std::uint16_t index, std::uint8_t sub) const noexcept {
  Frame f = can::make_frame(canopen::cob::sdo_tx + node_, 8);
  f.data[0] = b0;
  f.data[1] = static_cast<std::uint8_t>(index);
  f.data[2] = static_cast<std::uint8_t>(index >> 8);
  f.data[3] = sub;
  return f;
}

Frame SdoServer::abort(std::uint16_t index, std::uint8_t sub, std::uint32_t code) noexcept {
  Frame f = frame(0x80, index, sub);
  put_le(&f.data[4], code, 4);
  state_ = State::Idle;
  return f;
}

bool SdoServer::on_request(const Frame& req, ObjectAccess& od, Frame& out) noexcept {
  if (req.len != 8) return false;  // CiA 301: SDO frames are 8 bytes; anything else is ignored
  const std::uint8_t b0 = req.data[0];
  const auto index = static_cast<std::uint16_t>(req.data[1] | req.data[2] << 8);
  const std::uint8_t sub = req.data[3];
  switch (b0 >> 5) {
    case 1: {  // initiate download
      if (b0 & 0x02) {  // expedited: the data is in this frame
        const std::size_t n = (b0 & 0x01) ? 4 - ((b0 >> 2) & 3) : 4;
        const std::uint32_t r = od.write_object(index, sub, &req.data[4], n);
        if (r) return out = abort(index, sub, r), true;
        state_ = State::Idle;
        return out = frame(0x60, index, sub), true;
      }
      if (const std::uint32_t r = od.may_download(index, sub)) return out = abort(index, sub, r), true;
      const std::uint32_t size = (b0 & 1) ? get_le(&req.data[4], 4) : 0;
      if (size > buf_.size()) return out = abort(index, sub, ac::too_long), true;
      state_ = State::Download;
      index_ = index;
      sub_ = sub;
      toggle_ = false;
      len_ = size;
      pos_ = 0;
      return out = frame(0x60, index, sub), true;
    }
    case 0:  // download segment
      return out = download_segment(b0, req, od), true;
    case 2: {  // initiate upload
      const Entry* e = nullptr;
      const std::uint32_t r = od.read_object(index, sub, e);
      if (r) return out = abort(index, sub, r), true;
      if (e->len <= 4 && e->len > 0) {
        out = frame(static_cast<std::uint8_t>(0x43 | (4 - e->len) << 2), index, sub);
        std::memcpy(&out.data[4], e->data.data(), e->len);
        state_ = State::Idle;
        return true;
      }
      state_ = State::Upload;
      index_ = index;
      sub_ = sub;
      toggle_ = false;
      len_ = e->len;
      pos_ = 0;
      std::memcpy(buf_.data(), e->data.data(), e->len);
      out = frame(0x41, index, sub);
      put_le(&out.data[4], static_cast<std::uint32_t>(len_), 4);
      return true;
    }
    case 3:  // upload segment
      return out = upload_segment(b0, index, sub), true;
    case 4:  // abort from the client
      state_ = State::Idle;
      return false;
    default:
      return out = abort(index, sub, ac::bad_command), true;
  }
}

Frame SdoServer::download_segment(std::uint8_t b0, const Frame& req, ObjectAccess& od) noexcept {
  if (state_ != State::Download)
    return abort(static_cast<std::uint16_t>(req.data[1] | req.data[2] << 8), req.data[3], ac::bad_command);
  if (((b0 >> 4) & 1) != (toggle_ ? 1 : 0)) return abort(index_, sub_, ac::toggle);
  const std::size_t n = 7 - ((b0 >> 1) & 7);
  if (pos_ + n > buf_.size()) return abort(index_, sub_, ac::too_long);
  std::memcpy(buf_.data() + pos_, &req.data[1], n);
  pos_ += n;
  Frame r = can::make_frame(canopen::cob::sdo_tx + node_, 8);
  r.data[0] = static_cast<std::uint8_t>(0x20 | (toggle_ ? 0x10 : 0));
  toggle_ = !toggle_;
  if (b0 & 1) {  // last segment: write the whole value
    if (len_ && pos_ != len_) return abort(index_, sub_, ac::length_mismatch);
    if (const std::uint32_t w = od.write_object(index_, sub_, buf_.data(), pos_)) return abort(index_, sub_, w);
    state_ = State::Idle;
  }
  return r;
}

Frame SdoServer::upload_segment(std::uint8_t b0, std::uint16_t index, std::uint8_t sub) noexcept {
  if (state_ != State::Upload) return abort(index, sub, ac::bad_command);
  if (((b0 >> 4) & 1) != (toggle_ ? 1 : 0)) return abort(index_, sub_, ac::toggle);
  const std::size_t n = std::min<std::size_t>(7, len_ - pos_);
  const bool last = pos_ + n == len_;
  Frame g = can::make_frame(canopen::cob::sdo_tx + node_, 8);
  g.data[0] = static_cast<std::uint8_t>((toggle_ ? 0x10 : 0) | (7 - n) << 1 | (last ? 1 : 0));
  std::memcpy(&g.data[1], buf_.data() + pos_, n);
  pos_ += n;
  toggle_ = !toggle_;
  if (last) state_ = State::Idle;
  return g;
}

}  // namespace lindelta::sim::detail
