// Numbers typed by a person (command-line values): parsed strictly, checked
// finite and in range before any conversion, and explained in words a person
// reads: "'abc' is not a number", "nan is not a finite number", "must be in
// (0, 3600] s (got 1e+18)". Messages never echo more than a few dozen
// characters of the input nor print a number with more than 6 digits.
#pragma once
#include <optional>
#include <string>
#include <string_view>

namespace lindelta {

struct NumberRange {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  const char* unit = "";  // "s", "Hz", "kg": shown after the bounds
  bool integer = false;   // whole numbers only
  std::string describe() const;  // "in (0, 3600] s"
};

// Parses `text` as a number in `r`; on failure returns nullopt and sets `why`.
std::optional<double> parse_number(std::string_view text, const NumberRange& r, std::string& why);

// A number for messages: 6 significant digits, "1e+300", never 309 digits.
std::string short_number(double v);
// At most `max` characters of `text`, elided in the middle, control bytes shown as '?'.
std::string quote_input(std::string_view text, std::size_t max = 40);

}  // namespace lindelta
