#include "lindelta/canopen/emcy.hpp"

#include "lindelta/canopen/objects.hpp"

namespace lindelta::canopen {

bool decode_emcy(const can::Frame& f, Emcy& out) noexcept {
  if (f.rtr || f.error || f.len < 3) return false;
  out = Emcy{};
  out.code = static_cast<std::uint16_t>(f.data[0] | f.data[1] << 8);
  out.register_ = f.data[2];
  for (int i = 3; i < f.len && i < 8; ++i) out.vendor[i - 3] = f.data[i];
  return true;
}

can::Frame encode_emcy(std::uint8_t node, const Emcy& e) noexcept {
  can::Frame f = can::make_frame(cob::emcy + node, 8);
  f.data[0] = static_cast<std::uint8_t>(e.code);
  f.data[1] = static_cast<std::uint8_t>(e.code >> 8);
  f.data[2] = e.register_;
  for (int i = 0; i < 5; ++i) f.data[3 + i] = e.vendor[i];
  return f;
}

}  // namespace lindelta::canopen
