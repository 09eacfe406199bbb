#include "listen_address.hpp"

#include <charconv>

#include <boost/asio/ip/address.hpp>

#include "lindelta/serve/errors.hpp"

namespace lindelta::serve::detail {

ListenAddress parse_listen(std::string_view text) {
  const std::string what = "serve: listen address '" + std::string(text) + "': ";
  const auto colon = text.rfind(':');
  if (colon == std::string_view::npos) throw ConfigError(what + "expected HOST:PORT");
  std::string_view host = text.substr(0, colon);
  const std::string_view port = text.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (port.empty() || ec != std::errc() || end != port.data() + port.size() || value > 65535)
    throw ConfigError(what + "the port must be a number in [0, 65535]");
  ListenAddress a;
  a.host = host == "localhost" ? "127.0.0.1" : std::string(host);
  a.port = static_cast<std::uint16_t>(value);
  boost::system::error_code bad;
  const auto address = boost::asio::ip::make_address(a.host, bad);
  if (bad) throw ConfigError(what + "HOST must be an IP address or localhost");
  a.loopback = address.is_loopback();
  return a;
}

}  // namespace lindelta::serve::detail
