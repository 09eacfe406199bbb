// One TCP connection before it becomes a WebSocket: HTTP GET/HEAD of the
// static files, and the upgrade of /rpc after the origin and token checks.
#pragma once
#include <memory>
#include <optional>

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "net_context.hpp"

namespace lindelta::serve::detail {

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  // over_limit: answer the first request 503 and close.
  HttpSession(boost::asio::ip::tcp::socket&& socket, NetContext& ctx, ConnectionSlot slot, bool over_limit);
  void start();

 private:
  using Request = boost::beast::http::request<boost::beast::http::string_body>;
  void read();
  void on_read(boost::beast::error_code ec);
  void upgrade(Request&& req);
  void serve_file(const Request& req);
  void refuse(const Request& req, boost::beast::http::status status, std::string text);
  template <class Response>
  void send(Response&& res);

  boost::beast::tcp_stream stream_;
  boost::beast::flat_buffer buffer_;
  NetContext& ctx_;
  ConnectionSlot slot_;
  const bool over_limit_;
  std::optional<boost::beast::http::request_parser<boost::beast::http::string_body>> parser_;
  std::shared_ptr<void> response_;  // what async_write is sending
};

}  // namespace lindelta::serve::detail
