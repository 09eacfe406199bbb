// Everything of the server but the network: the method registry, the
// dispatch of one message, control, the topics and the fan-out of what the
// application publishes. The sessions (ws_session.cpp) feed it messages;
// tests feed it directly.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "lindelta/serve/server.hpp"
#include "rpc.hpp"
#include "session_state.hpp"

namespace lindelta::serve::detail {

class Core {
 public:
  Core(std::size_t max_pending_calls, std::function<void(std::string_view)> log);

  void add_method(std::string name, Access access, Server::Handler handler);
  void add_topic(std::string name, Delivery delivery);
  void on_disconnect(std::function<void(SessionId)> fn) { on_disconnect_ = std::move(fn); }
  void on_control_lost(std::function<void(SessionId, ControlLoss)> fn) { on_control_lost_ = std::move(fn); }

  // A new client; it receives what it subscribes to from now on.
  std::shared_ptr<SessionState> open(bool read_only, std::string peer, std::shared_ptr<Outbox> out);
  void handle(SessionState& s, std::string_view message);  // one message from the client
  // The client is gone: control released, callbacks run, unregistered. Once.
  void close(SessionState& s, const std::string& why);
  std::vector<std::shared_ptr<SessionState>> sessions() const;

  void publish(std::string_view topic, std::string_view params_json);
  SessionId holder() const noexcept { return holder_.load(); }
  std::uint64_t calls() const noexcept { return calls_.load(); }
  void log(const std::string& line) const { log_(line); }
  const std::shared_ptr<OutboxCounters>& counters() const noexcept { return counters_; }

 private:
  struct Method {
    Access access;
    std::function<void(SessionState&, Call&)> handler;
  };
  struct Topic {
    std::string name;
    Delivery delivery;
  };
  void dispatch(SessionState& s, Request& r);                  // with dispatch_mu_ held
  bool admitted(SessionState& s, const Method& m, Pending& p);  // with dispatch_mu_ held
  void invoke(SessionState& s, const Method& m, Request& r, std::shared_ptr<Pending> p);  // with dispatch_mu_ held
  void release_control(SessionState& s, ControlLoss why);       // with dispatch_mu_ held
  void builtin_subscribe(SessionState& s, Call& call);
  void builtin_control(SessionState& s, Call& call);
  void builtin_session(SessionState& s, Call& call);
  std::string topic_names() const;

  const std::size_t max_pending_;
  const std::function<void(std::string_view)> log_;
  const std::shared_ptr<OutboxCounters> counters_ = std::make_shared<OutboxCounters>();
  std::map<std::string, Method, std::less<>> methods_;
  std::vector<Topic> topics_;
  std::function<void(SessionId)> on_disconnect_;
  std::function<void(SessionId, ControlLoss)> on_control_lost_;

  std::mutex dispatch_mu_;  // handlers and callbacks run under it, one at a time
  std::atomic<SessionId> holder_{0};
  std::atomic<std::uint64_t> calls_{0};
  mutable std::mutex sessions_mu_;  // what publish() walks
  std::vector<std::shared_ptr<SessionState>> sessions_;
  SessionId next_id_ = 1;
};

}  // namespace lindelta::serve::detail
