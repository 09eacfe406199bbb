#include "ws_session.hpp"

#include <fmt/format.h>

#include "lindelta/serve/errors.hpp"
#include "rpc.hpp"

namespace lindelta::serve::detail {

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

WsSession::WsSession(tcp::socket&& socket, NetContext& ctx, ConnectionSlot slot, bool read_only)
    : ws_(std::move(socket)), ctx_(ctx), slot_(std::move(slot)), read_only_(read_only) {
  beast::error_code ec;
  const auto remote = beast::get_lowest_layer(ws_).socket().remote_endpoint(ec);
  peer_ = ec ? "?" : fmt::format("{}:{}", remote.address().to_string(), remote.port());
}

void WsSession::start(beast::http::request<beast::http::string_body> request) {
  beast::get_lowest_layer(ws_).expires_never();  // the websocket's own timeouts from here
  websocket::stream_base::timeout t{};
  t.handshake_timeout = std::chrono::seconds(5);
  t.idle_timeout = ctx_.options.idle_timeout;  // a ping at half of it; closed if nothing comes back
  t.keep_alive_pings = true;
  ws_.set_option(t);
  ws_.set_option(websocket::stream_base::decorator(
      [](websocket::response_type& res) { res.set(beast::http::field::server, "lindelta-serve"); }));
  ws_.read_message_max(ctx_.options.max_message_bytes);
  ws_.auto_fragment(false);
  ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
}

void WsSession::on_accept(beast::error_code ec) {
  if (ec) return;  // the handshake failed: nothing was opened
  ctx_.accepted.fetch_add(1);
  // The outbox's callbacks hold the session weakly and no executor: a
  // Responder may keep the outbox after the server (and its io_context) is gone.
  const std::weak_ptr<WsSession> weak = weak_from_this();
  out_ = std::make_shared<Outbox>(
      ctx_.limits, ctx_.core.counters(),
      [weak] {
        if (auto s = weak.lock()) net::post(s->ws_.get_executor(), [s] { s->write_next(); });
      },
      [weak](const std::string& why) {
        if (auto s = weak.lock()) s->abort(why);
      });
  state_ = ctx_.core.open(read_only_, peer_, out_);
  state_->shutdown = [weak] {
    if (auto s = weak.lock()) s->shutdown();
  };
  read();
}

void WsSession::read() {
  ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
}

void WsSession::on_read(beast::error_code ec) {
  if (ec) return end(ec);
  const std::string_view text(static_cast<const char*>(buffer_.cdata().data()), buffer_.size());
  if (ws_.got_text()) {
    ctx_.core.handle(*state_, text);
  } else {
    const std::string why = "Invalid Request: a binary message: send JSON as a text message";
    out_->push(std::make_shared<const std::string>(error_frame("null", code::invalid_request, why)), Clock::now());
  }
  buffer_.consume(buffer_.size());
  read();
}

void WsSession::write_next() {
  in_flight_ = out_->next(Clock::now());
  if (!in_flight_) {
    if (closing_) close_going_away();
    return;
  }
  ws_.text(true);
  ws_.async_write(net::buffer(*in_flight_), [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_write(ec); });
}

void WsSession::on_write(beast::error_code ec) {
  if (ec) {
    in_flight_.reset();
    out_->close();
    beast::get_lowest_layer(ws_).close();  // the read ends too, and with it the session
    return;
  }
  write_next();
}

void WsSession::abort(std::string why) {
  net::post(ws_.get_executor(), [self = shared_from_this(), why = std::move(why)] {
    if (self->end_reason_.empty()) self->end_reason_ = "disconnected: " + why;
    self->out_->close();
    beast::get_lowest_layer(self->ws_).close();
  });
}

void WsSession::shutdown() {
  net::post(ws_.get_executor(), [self = shared_from_this()] {
    self->closing_ = true;
    self->end_reason_ = "the server stopped";
    self->out_->seal();
    if (!self->out_->writing()) self->close_going_away();
  });
}

void WsSession::close_going_away() {
  ws_.async_close(websocket::close_code::going_away, [self = shared_from_this()](beast::error_code) {
    beast::get_lowest_layer(self->ws_).close();
  });
}

void WsSession::end(beast::error_code ec) {
  std::string why = end_reason_;
  if (why.empty() && ec == websocket::error::closed) why = "closed by the client";
  if (why.empty() && ec == beast::error::timeout) why = "nothing received within the idle timeout (half-open or hung)";
  if (why.empty()) why = ec.message();
  ctx_.core.close(*state_, why);
  beast::error_code ignored;
  beast::get_lowest_layer(ws_).socket().close(ignored);
}

}  // namespace lindelta::serve::detail
