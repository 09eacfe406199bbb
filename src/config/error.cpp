#include "lindelta/config/error.hpp"

#include <utility>

namespace lindelta {
namespace {
std::string format(const std::string& file, int line, const std::string& where,
                   const std::string& what) {
  std::string m = file;
  if (line > 0) m.append(":").append(std::to_string(line));
  m.append(": ");
  if (!where.empty()) m.append(where).append(": ");
  return m.append(what);
}
}  // namespace

ConfigError::ConfigError(std::string file, int line, std::string where, std::string what)
    : Error(ErrorKind::Config, format(file, line, where, what)),
      file_(std::move(file)),
      line_(line),
      where_(std::move(where)),
      problem_(std::move(what)) {}

}  // namespace lindelta
