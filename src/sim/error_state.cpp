#include "error_state.hpp"

namespace lindelta::sim::detail {

using canopen::Emcy;

std::uint8_t ErrorState::class_bits(std::uint16_t code) noexcept {
  switch (code >> 12) {
    case 0x2: return 0x02;  // current
    case 0x3: return 0x04;  // voltage
    case 0x4: return 0x08;  // temperature
    case 0x8:               // communication (0x81xx, 0x82xx), else device profile (CiA 402 monitoring)
      return (code >> 8) == 0x81 || (code >> 8) == 0x82 ? 0x10 : 0x20;
    case 0xF: return 0x80;  // manufacturer specific
    default: return 0x00;
  }
}

std::uint8_t ErrorState::error_register() const noexcept {
  std::uint8_t r = 0;
  for (std::size_t i = 0; i < n_; ++i) r |= static_cast<std::uint8_t>(0x01 | class_bits(codes_[i]));
  return r;
}

bool ErrorState::active(std::uint16_t code) const noexcept {
  for (std::size_t i = 0; i < n_; ++i)
    if (codes_[i] == code) return true;
  return false;
}

Emcy ErrorState::raise(std::uint16_t code) noexcept {
  if (!active(code)) {
    if (n_ == codes_.size()) {  // full: the oldest goes
      for (std::size_t i = 1; i < n_; ++i) codes_[i - 1] = codes_[i];
      --n_;
    }
    codes_[n_++] = code;
  }
  for (std::size_t i = kHistory - 1; i > 0; --i) history_[i] = history_[i - 1];
  history_[0] = code;
  if (history_n_ < kHistory) ++history_n_;
  Emcy e;
  e.code = code;
  e.register_ = error_register();
  return e;
}

bool ErrorState::clear(std::uint16_t code, Emcy& out) noexcept {
  std::size_t keep = 0;
  for (std::size_t i = 0; i < n_; ++i)
    if (codes_[i] != code) codes_[keep++] = codes_[i];
  if (keep == n_) return false;
  n_ = keep;
  out = Emcy{};
  out.register_ = error_register();
  return true;
}

bool ErrorState::clear_all(Emcy& out) noexcept {
  if (n_ == 0) return false;
  n_ = 0;
  out = Emcy{};
  return true;
}

}  // namespace lindelta::sim::detail
