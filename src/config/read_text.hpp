// Whole-file reads for the loaders, with the errors a user can act on.
#pragma once
#include <cstddef>
#include <string>

namespace lindelta::config_detail {

// The file's bytes; ConfigError if it is missing, not a regular file, unreadable
// or larger than max_bytes.
std::string read_text(const std::string& path, std::size_t max_bytes);

// Shortest decimal form that reads back as the same double, for messages.
std::string num(double v);

}  // namespace lindelta::config_detail
