// Frames a drive sends later than it decided to (an SDO server that answers
// late): a fixed-size queue, no allocation; beyond its capacity frames are lost,
// as from a drive whose transmit queue overflowed.
#pragma once
#include <array>
#include <cstddef>

#include "lindelta/can/frame.hpp"

namespace lindelta::sim::detail {

class DelayedFrames {
 public:
  void push(const can::Frame& f, can::Nanos due) noexcept {
    if (n_ < q_.size()) q_[n_++] = {f, due};
  }
  // Hands every frame due by `now` to send(frame), in order.
  template <class Send>
  void release(can::Nanos now, Send&& send) noexcept {
    std::size_t keep = 0;
    for (std::size_t i = 0; i < n_; ++i) {
      if (q_[i].due <= now) send(q_[i].frame);
      else q_[keep++] = q_[i];
    }
    n_ = keep;
  }
  void clear() noexcept { n_ = 0; }

 private:
  struct Item {
    can::Frame frame;
    can::Nanos due;
  };
  std::array<Item, 16> q_{};
  std::size_t n_ = 0;
};

}  // namespace lindelta::sim::detail
