#include "lindelta/serve/call.hpp"

#include "lindelta/serve/errors.hpp"
#include "rpc.hpp"
#include "session_state.hpp"

namespace lindelta::serve {
namespace detail {

Pending::Pending(std::shared_ptr<Outbox> o, std::string i, std::string m)
    : out(std::move(o)), id(std::move(i)), method(std::move(m)) {
  if (!id.empty()) out->pending_calls.fetch_add(1, std::memory_order_relaxed);
}

Pending::~Pending() {
  if (!answered.load()) send_error(code::internal_error, method + " returned no reply", {});
}

bool Pending::send(std::string frame) {
  if (answered.exchange(true)) return false;
  if (id.empty()) return false;
  out->pending_calls.fetch_sub(1, std::memory_order_relaxed);
  return out->push(std::make_shared<const std::string>(std::move(frame)), Clock::now());
}

bool Pending::send_result(std::string_view result_json) {
  if (!is_json(result_json)) {
    return send(error_frame(id, code::internal_error, method + ": the server's result is not valid JSON"));
  }
  return send(result_frame(id, result_json));
}

bool Pending::send_error(int code, std::string_view message, std::string_view data_json) {
  if (!data_json.empty() && !is_json(data_json)) data_json = {};
  return send(error_frame(id, code, message, data_json));
}

}  // namespace detail

bool Responder::reply(std::string_view result_json) const { return p_->send_result(result_json); }

bool Responder::fail(int code, std::string_view message, std::string_view data_json) const {
  return p_->send_error(code, message, data_json);
}

bool Responder::answered() const noexcept { return p_->answered.load(); }

Call::Call(std::string method, Params params, Responder responder, detail::SessionState& session)
    : method_(std::move(method)), params_(std::move(params)), later_(std::move(responder)), session_(session) {}

SessionId Call::session() const noexcept { return session_.id; }
bool Call::read_only() const noexcept { return session_.read_only; }
bool Call::holds_control() const noexcept { return session_.holder->load() == session_.id; }
void Call::at_disconnect(std::function<void()> fn) { session_.at_disconnect.push_back(std::move(fn)); }

}  // namespace lindelta::serve
