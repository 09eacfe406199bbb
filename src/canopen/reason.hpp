// Internal: a drive's "why not healthy" text, formatted into its fixed buffer
// (no allocation, safe on the cycle path). The first cause is kept.
#pragma once
#include <fmt/format.h>

#include <cstddef>
#include <utility>

namespace lindelta::canopen::detail {

template <std::size_t N, class... A>
void set_first(char (&buf)[N], fmt::format_string<A...> f, A&&... a) noexcept {
  if (buf[0]) return;
  const auto r = fmt::format_to_n(buf, N - 1, f, std::forward<A>(a)...);
  *r.out = '\0';
}

}  // namespace lindelta::canopen::detail
