#include "read_text.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <system_error>

#include "lindelta/config/error.hpp"
#include "lindelta/io/file_kind.hpp"

namespace lindelta::config_detail {

std::string read_text(const std::string& path, std::size_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st))
    throw ConfigError(path, 0, "", "cannot open the file: " +
                                       (ec ? ec.message() : std::string("no such file")));
  // io's one check for every file read: a FIFO or a device is never waited on.
  std::string why;
  const int fd = io::open_for_reading(path, why);
  if (fd < 0) throw ConfigError(path, 0, "", why.rfind("is ", 0) == 0 ? why : "cannot open the file: " + why);
  std::string text;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      throw ConfigError(path, 0, "", std::string("read error: ") + std::strerror(e));
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > max_bytes) {
      ::close(fd);
      throw ConfigError(path, 0, "", "file larger than " + std::to_string(max_bytes) + " bytes");
    }
  }
  ::close(fd);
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
