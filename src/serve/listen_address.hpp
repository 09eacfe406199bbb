// --listen HOST:PORT, checked: HOST an IPv4 or IPv6 address ("[::1]:7470")
// or "localhost"; whether it is a loopback one decides if a token is needed.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>

namespace lindelta::serve::detail {

struct ListenAddress {
  std::string host;  // the address as given ("localhost" becomes 127.0.0.1)
  std::uint16_t port = 0;
  bool loopback = false;  // 127.0.0.0/8 or ::1
};

ListenAddress parse_listen(std::string_view text);  // throws ConfigError naming the text

}  // namespace lindelta::serve::detail
