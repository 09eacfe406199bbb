// One WebSocket client on /rpc: reads messages into the Core, writes what
// its Outbox holds, one write at a time, on the connection's strand.
#pragma once
#include <memory>
#include <string>

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "net_context.hpp"

namespace lindelta::serve::detail {

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(boost::asio::ip::tcp::socket&& socket, NetContext& ctx, ConnectionSlot slot, bool read_only);
  void start(boost::beast::http::request<boost::beast::http::string_body> request);

 private:
  void on_accept(boost::beast::error_code ec);
  void read();
  void on_read(boost::beast::error_code ec);
  void write_next();
  void on_write(boost::beast::error_code ec);
  void abort(std::string why);  // any thread
  void shutdown();              // any thread
  void close_going_away();
  void end(boost::beast::error_code ec);

  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  boost::beast::flat_buffer buffer_;
  NetContext& ctx_;
  ConnectionSlot slot_;
  const bool read_only_;
  std::string peer_;
  std::shared_ptr<Outbox> out_;
  std::shared_ptr<SessionState> state_;
  Text in_flight_;          // the message async_write is sending
  std::string end_reason_;  // why we closed it, when we did
  bool closing_ = false;
};

}  // namespace lindelta::serve::detail
