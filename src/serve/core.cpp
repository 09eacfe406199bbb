#include "core.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "params_node.hpp"

namespace lindelta::serve::detail {

Core::Core(std::size_t max_pending_calls, std::function<void(std::string_view)> log)
    : max_pending_(max_pending_calls), log_(std::move(log)) {
  methods_["subscribe"] = {Access::read, [this](SessionState& s, Call& c) { builtin_subscribe(s, c); }};
  methods_["control"] = {Access::command, [this](SessionState& s, Call& c) { builtin_control(s, c); }};
  methods_["session"] = {Access::read, [this](SessionState& s, Call& c) { builtin_session(s, c); }};
}

void Core::add_method(std::string name, Access access, Server::Handler handler) {
  if (name.empty() || name.rfind("rpc.", 0) == 0) throw std::invalid_argument("serve: method name '" + name + "' is not allowed");
  if (!handler) throw std::invalid_argument("serve: method '" + name + "' has no handler");
  const auto [it, added] = methods_.try_emplace(name, Method{access, [h = std::move(handler)](SessionState&, Call& c) { h(c); }});
  if (!added) throw std::invalid_argument("serve: method '" + name + "' is already registered (subscribe, control and session are the server's own)");
}

void Core::add_topic(std::string name, Delivery delivery) {
  if (name.empty()) throw std::invalid_argument("serve: a topic needs a name");
  for (const Topic& t : topics_)
    if (t.name == name) throw std::invalid_argument("serve: topic '" + name + "' is already registered");
  topics_.push_back({std::move(name), delivery});
}

std::shared_ptr<SessionState> Core::open(bool read_only, std::string peer, std::shared_ptr<Outbox> out) {
  auto s = std::make_shared<SessionState>();
  s->read_only = read_only;
  s->peer = std::move(peer);
  s->out = std::move(out);
  s->holder = &holder_;
  {
    std::lock_guard lock(sessions_mu_);
    s->id = next_id_++;
    sessions_.push_back(s);
  }
  log(fmt::format("serve: client {} connected from {}{}", s->id, s->peer, read_only ? " (read-only: no token)" : ""));
  return s;
}

void Core::handle(SessionState& s, std::string_view message) {
  calls_.fetch_add(1, std::memory_order_relaxed);
  auto parsed = parse_request(message);
  if (auto* error = std::get_if<std::string>(&parsed)) {
    s.out->push(std::make_shared<const std::string>(std::move(*error)), Clock::now());
    return;
  }
  std::lock_guard lock(dispatch_mu_);
  if (!s.ended) dispatch(s, std::get<Request>(parsed));
}

void Core::dispatch(SessionState& s, Request& r) {
  if (!r.id.empty() && s.out->pending_calls.load() >= max_pending_) {
    const std::string why = fmt::format("{} refused: {} calls of this client are still unanswered", r.method, max_pending_);
    s.out->push(std::make_shared<const std::string>(error_frame(r.id, code::too_many_calls, why)), Clock::now());
    return;
  }
  auto p = std::make_shared<Pending>(s.out, r.id, r.method);
  const auto it = methods_.find(r.method);
  if (it == methods_.end()) {
    p->send_error(code::method_not_found, "Method not found: " + r.method, Json{{"method", r.method}}.dump(-1, ' ', false, Json::error_handler_t::replace));
    return;
  }
  if (admitted(s, it->second, *p)) invoke(s, it->second, r, std::move(p));
}

bool Core::admitted(SessionState& s, const Method& m, Pending& p) {
  if (m.access != Access::read && s.read_only) {
    p.send_error(code::read_only, p.method + " needs the token: this connection is read-only", {});
    return false;
  }
  if (m.access != Access::motion) return true;
  const SessionId holder = holder_.load();
  if (holder != 0 && holder != s.id) {
    p.send_error(code::control_held, fmt::format("{} refused: control is held by client {}", p.method, holder),
                 Json{{"holder", holder}}.dump());
    return false;
  }
  if (holder == 0) {
    holder_.store(s.id);
    log(fmt::format("serve: client {} took control (by calling {})", s.id, p.method));
  }
  return true;
}

void Core::invoke(SessionState& s, const Method& m, Request& r, std::shared_ptr<Pending> p) {
  Params params;
  if (r.params) {
    if (!r.params->is_object()) {
      p->send_error(code::invalid_params, "params must be an object (parameters by name)", R"({"param":"params"})");
      return;
    }
    params = Params(std::make_shared<const Params::Node>(Params::Node{r.params, r.params.get()}), "");
  }
  Call call(r.method, std::move(params), Responder(std::move(p)), s);
  try {
    m.handler(s, call);
  } catch (const BadParams& e) {
    call.later().fail(code::invalid_params, e.what(), Json{{"param", e.param()}}.dump(-1, ' ', false, Json::error_handler_t::replace));
  } catch (const AppError& e) {
    call.later().fail(e.code(), e.what(), e.data());
  } catch (const std::exception& e) {
    log(fmt::format("serve: {} (client {}) threw: {}", r.method, s.id, e.what()));
    call.later().fail(code::internal_error, r.method + ": " + e.what());
  }
}

void Core::release_control(SessionState& s, ControlLoss why) {
  holder_.store(0);
  log(fmt::format("serve: client {} {} control", s.id, why == ControlLoss::released ? "released" : "lost (disconnected)"));
  if (!on_control_lost_) return;
  try {
    on_control_lost_(s.id, why);
  } catch (const std::exception& e) {
    log(fmt::format("serve: the control-lost callback threw: {}", e.what()));
  }
}

void Core::close(SessionState& s, const std::string& why) {
  std::lock_guard lock(dispatch_mu_);
  if (s.ended) return;
  s.ended = true;
  s.out->close();
  {
    std::lock_guard slock(sessions_mu_);
    sessions_.erase(std::remove_if(sessions_.begin(), sessions_.end(), [&](const auto& p) { return p.get() == &s; }), sessions_.end());
  }
  if (holder_.load() == s.id) release_control(s, ControlLoss::disconnected);
  std::vector<std::function<void()>> fns;
  fns.swap(s.at_disconnect);
  for (auto& fn : fns) {
    try {
      fn();
    } catch (const std::exception& e) {
      log(fmt::format("serve: a disconnect callback of client {} threw: {}", s.id, e.what()));
    }
  }
  try {
    if (on_disconnect_) on_disconnect_(s.id);
  } catch (const std::exception& e) {
    log(fmt::format("serve: the disconnect callback threw: {}", e.what()));
  }
  log(fmt::format("serve: client {} disconnected: {} ({} notifications dropped)", s.id, why, s.out->dropped()));
}

std::vector<std::shared_ptr<SessionState>> Core::sessions() const {
  std::lock_guard lock(sessions_mu_);
  return sessions_;
}

void Core::publish(std::string_view topic, std::string_view params_json) {
  const auto t = std::find_if(topics_.begin(), topics_.end(), [&](const Topic& x) { return x.name == topic; });
  if (t == topics_.end()) throw std::invalid_argument("serve::publish: unknown topic '" + std::string(topic) + "'");
  if (!is_json(params_json)) throw std::invalid_argument("serve::publish(" + std::string(topic) + "): params are not valid JSON");
  const auto text = std::make_shared<const std::string>(notification_frame(topic, params_json));
  const std::size_t index = static_cast<std::size_t>(t - topics_.begin());
  const bool sampled = t->delivery == Delivery::sampled;
  const Clock::time_point now = Clock::now();
  std::lock_guard lock(sessions_mu_);
  for (const auto& s : sessions_) s->out->offer(index, sampled, text, now);
}

}  // namespace lindelta::serve::detail
