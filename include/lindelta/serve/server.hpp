// lindelta's network side: JSON-RPC 2.0 over WebSocket at ws://HOST:PORT/rpc
// and static files over HTTP on the same port, on the server's own threads
// (Boost.Beast; docs/serve.md has the protocol). The application registers
// methods and topics before start(), then publishes from any non-real-time
// thread. Nothing a client does blocks a publisher or another client.
#pragma once
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "lindelta/serve/call.hpp"
#include "lindelta/serve/errors.hpp"
#include "lindelta/serve/params.hpp"

namespace lindelta::serve {

// Who may call a method. `read`: any client, also one connected without the
// token where read-only clients are allowed. `command`: a client with the
// token (stop belongs here: always accepted). `motion`: a client with the
// token that holds control; one that calls it while nobody holds control is
// given control, while another holds it the call fails with code::control_held.
enum class Access { read, command, motion };

// How a topic reaches its subscribers. `sampled`: at most the subscriber's
// `rate`; when a client falls behind the oldest queued samples are dropped
// and counted (motion). `every`: each message, never dropped; a client that
// cannot take them is disconnected (state, done, fault).
enum class Delivery { sampled, every };

enum class ControlLoss { released, disconnected };

struct Options {
  std::string listen = "127.0.0.1:7470";  // HOST:PORT; port 0 picks a free one (port())
  std::string static_dir;                  // HTTP GET serves files from here; empty: 404
  std::string token_file;                  // required for a non-loopback HOST
  bool read_only_without_token = false;    // no token: read methods only (else refused)
  int threads = 1;                         // 1 or 2
  std::size_t max_connections = 16;        // HTTP and WebSocket; over it: 503
  std::size_t max_message_bytes = 64 * 1024;
  std::size_t max_pending_calls = 64;      // per client: calls not answered yet
  std::size_t max_queued_samples = 64;     // per client: sampled notifications waiting to go out
  std::size_t max_queued_bytes = 4 << 20;  // per client: everything waiting; over it: disconnected
  std::size_t send_buffer_bytes = 256 << 10;  // the kernel's per-socket buffer (SO_SNDBUF); 0: system's
  std::chrono::milliseconds idle_timeout{10000};  // nothing received: ping at half, close at whole
  std::chrono::milliseconds stall_timeout{5000};  // one message not taken for this long: disconnected
  std::function<void(std::string_view)> log;      // one line per event; default: stderr
};

struct Stats {
  std::size_t sessions = 0;          // WebSocket clients connected now
  std::uint64_t accepted = 0;        // WebSocket handshakes completed
  std::uint64_t refused_limit = 0;   // connections over max_connections
  std::uint64_t refused_auth = 0;    // handshakes without a valid token (when required)
  std::uint64_t calls = 0;           // messages received on /rpc
  std::uint64_t notifications = 0;   // notifications queued for clients
  std::uint64_t dropped = 0;         // sampled notifications dropped for slow clients
  std::uint64_t disconnected_slow = 0;  // clients disconnected for not reading
};

class Server {
 public:
  using Handler = std::function<void(Call&)>;

  // Checks the options and reads the token file; throws ConfigError.
  explicit Server(Options options);
  ~Server();  // stop(); from a server thread that is std::terminate (it cannot join itself)
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Before start(). Names `subscribe`, `control` and `session` are the server's own.
  void add_method(std::string name, Access access, Handler handler);
  void add_topic(std::string name, Delivery delivery);
  // Called on a server thread, never at the same time as a handler.
  void on_disconnect(std::function<void(SessionId)> fn);
  void on_control_lost(std::function<void(SessionId, ControlLoss)> fn);

  void start();  // binds and listens; throws ConfigError naming the address
  // Sends going-away closes, waits up to 1 s for them, joins the threads; the
  // disconnect callbacks run. Idempotent. Not from a handler (std::logic_error).
  void stop();
  std::uint16_t port() const;  // the bound port, after start()

  // Any thread; `params_json` is a JSON value's text (std::invalid_argument
  // if not, or if the topic is unknown). Serialised once for all clients.
  void publish(std::string_view topic, std::string_view params_json);
  std::optional<SessionId> control_holder() const;
  Stats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lindelta::serve
