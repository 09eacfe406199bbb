#include "http_session.hpp"

#include <boost/asio/dispatch.hpp>
#include <boost/beast/websocket.hpp>

#include "static_files.hpp"
#include "token.hpp"
#include "ws_session.hpp"

namespace lindelta::serve::detail {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

HttpSession::HttpSession(tcp::socket&& socket, NetContext& ctx, ConnectionSlot slot, bool over_limit)
    : stream_(std::move(socket)), ctx_(ctx), slot_(std::move(slot)), over_limit_(over_limit) {}

void HttpSession::start() {
  net::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->read(); });
}

void HttpSession::read() {
  parser_.emplace();
  parser_->header_limit(8 * 1024);
  parser_->body_limit(8 * 1024);
  stream_.expires_after(std::chrono::seconds(30));
  http::async_read(stream_, buffer_, *parser_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
}

void HttpSession::on_read(beast::error_code ec) {
  if (ec == http::error::header_limit || ec == http::error::body_limit) {
    Request req;
    req.version(11);
    const bool header = ec == http::error::header_limit;
    return refuse(req, header ? http::status::request_header_fields_too_large : http::status::payload_too_large,
                  header ? "request header over 8 KiB\n" : "request body over 8 KiB\n");
  }
  if (ec) {  // end of stream, timeout, a malformed request: close
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    return;
  }
  Request req = parser_->release();
  if (over_limit_) {
    ctx_.refused_limit.fetch_add(1);
    return refuse(req, http::status::service_unavailable, "too many connections\n");
  }
  if (beast::websocket::is_upgrade(req)) return upgrade(std::move(req));
  if (req.method() != http::verb::get && req.method() != http::verb::head)
    return refuse(req, http::status::method_not_allowed, "only GET and HEAD\n");
  serve_file(req);
}

namespace {

std::string_view path_of(std::string_view target) { return target.substr(0, target.find('?')); }

// A browser page may open /rpc only from this server's own origin: a page of
// another site open in the operator's browser must not reach the robot.
bool same_origin(const http::request<http::string_body>& req) {
  const auto origin = req.find(http::field::origin);
  if (origin == req.end()) return true;  // not a browser
  const std::string host(req[http::field::host]);
  return origin->value() == "http://" + host || origin->value() == "https://" + host;
}

}  // namespace

void HttpSession::upgrade(Request&& req) {
  if (path_of(req.target()) != "/rpc") return refuse(req, http::status::not_found, "the WebSocket is at /rpc\n");
  if (!same_origin(req)) return refuse(req, http::status::forbidden, "a page of another origin may not open /rpc\n");
  bool read_only = false;
  if (!ctx_.token.empty()) {
    const TokenCheck check = check_token(ctx_.token, req[http::field::authorization], req.target());
    if (check == TokenCheck::absent && ctx_.options.read_only_without_token) {
      read_only = true;
    } else if (check != TokenCheck::right) {
      ctx_.refused_auth.fetch_add(1);
      ctx_.core.log(std::string("serve: refused a client: ") + (check == TokenCheck::absent ? "no token" : "wrong token"));
      return refuse(req, http::status::unauthorized, check == TokenCheck::absent ? "a token is required\n" : "wrong token\n");
    }
  }
  std::make_shared<WsSession>(stream_.release_socket(), ctx_, std::move(slot_), read_only)->start(std::move(req));
}

void HttpSession::serve_file(const Request& req) {
  const auto file = static_file(ctx_.options.static_dir, req.target());
  if (!file) return refuse(req, http::status::not_found, "not found\n");
  http::file_body::value_type body;
  beast::error_code ec;
  body.open(file->c_str(), beast::file_mode::scan, ec);
  if (ec) return refuse(req, http::status::not_found, "not found\n");
  const auto size = body.size();
  http::response<http::file_body> res{http::status::ok, req.version()};
  res.set(http::field::server, "lindelta-serve");
  res.set(http::field::content_type, content_type(*file));
  res.set(http::field::cache_control, "no-cache");
  res.set("X-Content-Type-Options", "nosniff");
  res.keep_alive(req.keep_alive());
  if (req.method() == http::verb::head) {
    http::response<http::empty_body> head{http::status::ok, req.version()};
    head.base() = res.base();
    head.content_length(size);
    return send(std::move(head));
  }
  res.body() = std::move(body);
  res.content_length(size);
  send(std::move(res));
}

void HttpSession::refuse(const Request& req, http::status status, std::string text) {
  http::response<http::string_body> res{status, req.version()};
  res.set(http::field::server, "lindelta-serve");
  res.set(http::field::content_type, "text/plain; charset=utf-8");
  if (status == http::status::method_not_allowed) res.set(http::field::allow, "GET, HEAD");
  // Refused upgrades and the over-limit close the connection; a plain 404 keeps it.
  res.keep_alive(req.keep_alive() && status == http::status::not_found && !beast::websocket::is_upgrade(req));
  res.body() = req.method() == http::verb::head ? std::string() : std::move(text);
  res.prepare_payload();
  send(std::move(res));
}

template <class Response>
void HttpSession::send(Response&& res) {
  auto sp = std::make_shared<std::decay_t<Response>>(std::forward<Response>(res));
  response_ = sp;
  http::async_write(stream_, *sp, [self = shared_from_this(), close = sp->need_eof()](beast::error_code ec, std::size_t) {
    self->response_.reset();
    if (ec || close) {
      beast::error_code ignored;
      self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
      return;
    }
    self->read();
  });
}

}  // namespace lindelta::serve::detail
