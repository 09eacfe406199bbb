// The drive's errors (CiA 301 §7.2.7 EMCY, 0x1001 error register, 0x1003
// pre-defined error field): which are active, the register they make (the
// generic bit 0 with any error, plus each error's class bit), and the
// history, newest first. Raising or clearing one gives the EMCY to send:
// the code with the register after the change, or 0x0000 (error reset) when
// an error is gone.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>

#include "lindelta/canopen/emcy.hpp"

namespace lindelta::sim::detail {

class ErrorState {
 public:
  static constexpr std::size_t kHistory = 8;  // 0x1003 sub-indices 1..8

  // Register bits of an error code's class (without the generic bit).
  static std::uint8_t class_bits(std::uint16_t code) noexcept;

  // An error occurs: active (once) and in the history; the EMCY to send.
  canopen::Emcy raise(std::uint16_t code) noexcept;
  // An error is gone: false if it was not active, else the error-reset EMCY in `out`.
  bool clear(std::uint16_t code, canopen::Emcy& out) noexcept;
  // Every error is gone (fault reset, NMT reset): false if none was active.
  bool clear_all(canopen::Emcy& out) noexcept;
  bool active(std::uint16_t code) const noexcept;

  std::uint8_t error_register() const noexcept;  // 0x1001
  std::uint16_t last_code() const noexcept { return n_ ? codes_[n_ - 1] : 0; }  // 0x603F
  // 0x1003: number of entries and entry i (1 = newest).
  std::uint8_t history_count() const noexcept { return history_n_; }
  std::uint32_t history(std::size_t i) const noexcept { return i >= 1 && i <= history_n_ ? history_[i - 1] : 0; }
  void clear_history() noexcept { history_n_ = 0; }  // 0x1003:0 = 0 written

 private:
  std::array<std::uint16_t, 8> codes_{};  // active, oldest first
  std::size_t n_ = 0;
  std::array<std::uint32_t, kHistory> history_{};
  std::uint8_t history_n_ = 0;
};

}  // namespace lindelta::sim::detail
