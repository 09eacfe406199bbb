#include "lindelta/config/number_text.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

namespace lindelta {

std::string short_number(double v) { return fmt::format("{:.6g}", v); }

std::string quote_input(std::string_view text, std::size_t max) {
  std::string s;
  const auto put = [&](std::string_view part) {
    for (const char c : part) s += static_cast<unsigned char>(c) < 0x20 || c == 0x7f ? '?' : c;
  };
  if (text.size() <= max) {
    put(text);
  } else {
    put(text.substr(0, max / 2));
    s += "…";
    put(text.substr(text.size() - max / 2));
    s += fmt::format(" ({} characters)", text.size());
  }
  return "'" + s + "'";
}

std::string NumberRange::describe() const {
  const bool no_lo = lo <= -1e300, no_hi = hi >= 1e300;
  std::string s;
  if (no_lo && no_hi)
    s = "finite";
  else if (no_hi)
    s = (lo_open ? "> " : ">= ") + short_number(lo);
  else if (no_lo)
    s = (hi_open ? "< " : "<= ") + short_number(hi);
  else
    s = fmt::format("in {}{}, {}{}", lo_open ? "(" : "[", short_number(lo), short_number(hi), hi_open ? ")" : "]");
  if (*unit) s += fmt::format(" {}", unit);
  if (integer) s += " (a whole number)";
  return s;
}

std::optional<double> parse_number(std::string_view text, const NumberRange& r, std::string& why) {
  std::string_view t = text;
  while (!t.empty() && (t.front() == ' ' || t.front() == '\t')) t.remove_prefix(1);
  while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.remove_suffix(1);
  if (t.empty()) {
    why = "empty: expected a number " + r.describe();
    return std::nullopt;
  }
  if (t.front() == '+') t.remove_prefix(1);  // from_chars takes '-' only
  double v = 0;
  const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
  if (res.ptr != t.data() + t.size() || (res.ec != std::errc() && res.ec != std::errc::result_out_of_range)) {
    why = quote_input(text) + " is not a number";
    return std::nullopt;
  }
  if (res.ec == std::errc::result_out_of_range) {  // beyond double, or a denormal underflow
    why = fmt::format("{} is too large or too small for a number; must be {}", quote_input(text), r.describe());
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    why = fmt::format("{} is not a finite number; must be {}", quote_input(text), r.describe());
    return std::nullopt;
  }
  const bool above = r.lo_open ? v > r.lo : v >= r.lo;
  const bool below = r.hi_open ? v < r.hi : v <= r.hi;
  if (!above || !below) {
    why = fmt::format("must be {} (got {})", r.describe(), short_number(v));
    return std::nullopt;
  }
  if (r.integer && v != std::floor(v)) {
    why = fmt::format("must be a whole number (got {})", short_number(v));
    return std::nullopt;
  }
  return v;
}

}  // namespace lindelta
