#include "read_text.hpp"

#include <cerrno>
#include <cmath>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <system_error>

#include "lindelta/config/error.hpp"

namespace lindelta::config_detail {

std::string read_text(const std::string& path, std::size_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st))
    throw ConfigError(path, 0, "", "cannot open the file: " +
                                       (ec ? ec.message() : std::string("no such file")));
  if (!fs::is_regular_file(st)) throw ConfigError(path, 0, "", "not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, 0, "", std::string("cannot open the file: ") + std::strerror(errno));
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes)
      throw ConfigError(path, 0, "", "file larger than " + std::to_string(max_bytes) + " bytes");
  }
  if (in.bad()) throw ConfigError(path, 0, "", "read error");
  return text;
}

std::string num(double v) {
  char buf[400];
  const double a = std::abs(v);
  const bool plain = a == 0 || (a >= 1e-5 && a < 1e16);  // 100000, not 1e+05
  const auto r = plain ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed)
                       : std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace lindelta::config_detail
