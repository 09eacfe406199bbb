#include "token.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "lindelta/serve/errors.hpp"

namespace lindelta::serve::detail {

std::string read_token_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw ConfigError(fmt::format("serve: token file {}: {}", path, std::strerror(errno)));
  if ((st.st_mode & 077) != 0)
    throw ConfigError(fmt::format("serve: token file {}: readable by others (mode {:o}): chmod 600 {}", path, st.st_mode & 0777, path));
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) throw ConfigError(fmt::format("serve: token file {}: cannot be read", path));
  std::string token = text.str();
  while (!token.empty() && (token.back() == '\n' || token.back() == '\r')) token.pop_back();
  if (token.size() < 16) throw ConfigError(fmt::format("serve: token file {}: the token must be at least 16 characters", path));
  for (const char c : token)
    if (c <= ' ' || c > '~') throw ConfigError(fmt::format("serve: token file {}: one line of printable characters without spaces expected", path));
  return token;
}

std::string percent_decode(std::string_view text, bool& ok) {
  ok = true;
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '%') {
      out += text[i];
      continue;
    }
    if (i + 2 >= text.size()) {
      ok = false;
      return out;
    }
    int value = 0;
    for (int k = 1; k <= 2; ++k) {
      const char c = text[i + static_cast<std::size_t>(k)];
      const int d = (c >= '0' && c <= '9') ? c - '0' : (c >= 'a' && c <= 'f') ? c - 'a' + 10 : (c >= 'A' && c <= 'F') ? c - 'A' + 10 : -1;
      if (d < 0) {
        ok = false;
        return out;
      }
      value = value * 16 + d;
    }
    out += static_cast<char>(value);
    i += 2;
  }
  return out;
}

namespace {

bool same(std::string_view a, std::string_view b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ (i < b.size() ? b[i] : 0));
  return diff == 0;
}

std::string_view query_token(std::string_view target, bool& present) {
  present = false;
  const auto q = target.find('?');
  if (q == std::string_view::npos) return {};
  std::string_view query = target.substr(q + 1);
  while (!query.empty()) {
    const auto amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    if (pair.rfind("token=", 0) == 0) {
      present = true;
      return pair.substr(6);
    }
    if (amp == std::string_view::npos) break;
    query = query.substr(amp + 1);
  }
  return {};
}

}  // namespace

TokenCheck check_token(std::string_view expected, std::string_view authorization, std::string_view target) {
  if (!authorization.empty()) {
    constexpr std::string_view bearer = "Bearer ";
    if (authorization.rfind(bearer, 0) != 0) return TokenCheck::wrong;
    return same(authorization.substr(bearer.size()), expected) ? TokenCheck::right : TokenCheck::wrong;
  }
  bool present = false;
  const std::string_view raw = query_token(target, present);
  if (!present) return TokenCheck::absent;
  bool ok = false;
  const std::string token = percent_decode(raw, ok);
  return ok && same(token, expected) ? TokenCheck::right : TokenCheck::wrong;
}

}  // namespace lindelta::serve::detail
