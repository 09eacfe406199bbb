// Text placed between the quotes of a JSON string: `"` and `\` escaped,
// control characters as \n, \t or \u00XX (RFC 8259 §7), so a cause or a file
// name with a newline or a quote still leaves report.json valid and whole.
#pragma once
#include <string>
#include <string_view>

namespace lindelta::io {

std::string json_escape(std::string_view text);

}  // namespace lindelta::io
