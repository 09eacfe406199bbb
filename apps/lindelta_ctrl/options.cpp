#include "options.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "lindelta/run/exit_status.hpp"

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

std::string parse_problem(const CLI::App& app, const CLI::ParseError& e) {
  if (dynamic_cast<const CLI::RequiredError*>(&e)) {
    const std::vector<std::string> extra = app.remaining(true);
    if (!extra.empty())
      return fmt::format("The following argument{} not expected: {}", extra.size() > 1 ? "s were" : " was",
                         fmt::join(extra, " "));
  }
  return e.what();
}

void reject_empty_values(const CLI::App& app) {
  for (const CLI::Option* o : app.get_options())
    for (const std::string& r : o->results())
      if (r.empty())
        throw lindelta::run::StatusError(lindelta::run::ExitStatus::Usage,
                                         fmt::format("{}: an empty value (give one, or leave the flag out)", o->get_name()));
  for (const CLI::App* sub : app.get_subcommands()) reject_empty_values(*sub);
}

}  // namespace lindelta_ctrl
