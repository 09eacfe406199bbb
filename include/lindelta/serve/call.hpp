// One JSON-RPC call as a method handler sees it, and the Responder that
// answers it, now or later from any thread (a move is planned off the network
// thread and answered when its plan is checked).
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "lindelta/serve/params.hpp"

namespace lindelta::serve {

using SessionId = std::uint64_t;  // one WebSocket connection; never reused while the server runs

namespace detail {
struct Pending;
struct SessionState;
}  // namespace detail

// Copyable; every copy answers the same call. The first reply wins, later
// ones return false. When the last copy goes without a reply, the client gets
// -32603 "no reply". A reply to a notification (a call without id) or to a
// client that has gone is dropped. Thread-safe; never blocks on the client.
class Responder {
 public:
  bool reply(std::string_view result_json = "null") const;  // JSON text; invalid text → -32603
  bool fail(int code, std::string_view message, std::string_view data_json = {}) const;
  bool answered() const noexcept;

  explicit Responder(std::shared_ptr<detail::Pending> pending) : p_(std::move(pending)) {}

 private:
  std::shared_ptr<detail::Pending> p_;
};

class Call {
 public:
  const std::string& method() const noexcept { return method_; }
  const Params& params() const noexcept { return params_; }
  SessionId session() const noexcept;
  bool read_only() const noexcept;       // connected without the token
  bool holds_control() const noexcept;

  // Answer now. A handler that returns without replying, throwing or taking
  // later() is answered -32603. Throwing AppError or BadParams answers that error.
  void reply(std::string_view result_json = "null") { later_.reply(result_json); }
  Responder later() noexcept { return later_; }
  // Runs once when this client disconnects (or the server stops), on a server
  // thread, never at the same time as a handler: a jog's dead-man, for instance.
  void at_disconnect(std::function<void()> fn);

  Call(std::string method, Params params, Responder responder, detail::SessionState& session);

 private:
  std::string method_;
  Params params_;
  Responder later_;
  detail::SessionState& session_;
};

}  // namespace lindelta::serve
