#include "options.hpp"

#include <fmt/format.h>

namespace lindelta_ctrl {

CLI::Validator number_in(const lindelta::NumberRange& r) {
  return CLI::Validator(
      [r](std::string& text) -> std::string {
        std::string why;
        const auto v = lindelta::parse_number(text, r, why);
        if (!v) return why;
        text = fmt::format("{:.17g}", *v);  // what CLI11 then converts, exactly the checked value
        return {};
      },
      r.integer ? "INT" : "NUMBER");
}

}  // namespace lindelta_ctrl
