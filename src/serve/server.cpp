#include "lindelta/serve/server.hpp"

#include <cstdio>
#include <thread>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <fmt/format.h>

#include "core.hpp"
#include "http_session.hpp"
#include "listen_address.hpp"
#include "net_context.hpp"
#include "token.hpp"

namespace lindelta::serve {

namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

thread_local bool on_server_thread = false;

Options checked(Options o) {
  if (o.threads < 1 || o.threads > 2) throw ConfigError(fmt::format("serve: threads must be 1 or 2, not {}", o.threads));
  if (o.max_connections < 1) throw ConfigError("serve: max_connections must be at least 1");
  if (o.max_message_bytes < 1024) throw ConfigError("serve: max_message_bytes must be at least 1024");
  if (o.max_queued_samples < 1 || o.max_queued_bytes < o.max_message_bytes)
    throw ConfigError("serve: max_queued_samples must be >= 1 and max_queued_bytes >= max_message_bytes");
  if (o.idle_timeout.count() < 100 || o.stall_timeout.count() < 100)
    throw ConfigError("serve: idle_timeout and stall_timeout must be at least 100 ms");
  if (!o.log) o.log = [](std::string_view line) { std::fprintf(stderr, "%.*s\n", static_cast<int>(line.size()), line.data()); };
  return o;
}

}  // namespace

struct Server::Impl {
  explicit Impl(Options o)
      : options(checked(std::move(o))),
        address(detail::parse_listen(options.listen)),
        core(options.max_pending_calls, options.log),
        ctx{options, core, options.token_file.empty() ? std::string() : detail::read_token_file(options.token_file),
            {options.max_queued_samples, options.max_queued_bytes, options.stall_timeout}},
        ioc(options.threads) {
    if (!address.loopback && ctx.token.empty())
      throw ConfigError(fmt::format("serve: {} is not a loopback address: listening on it needs a token file (--token-file FILE)", options.listen));
  }
  void accept();

  const Options options;
  const detail::ListenAddress address;
  detail::Core core;  // outlives the io_context: the sessions it destroys refer to it
  detail::NetContext ctx;
  net::io_context ioc;
  std::optional<tcp::acceptor> acceptor;
  std::optional<net::steady_timer> retry;  // on the acceptor's strand
  std::optional<net::executor_work_guard<net::io_context::executor_type>> work;
  std::vector<std::thread> threads;
  std::uint16_t port = 0;
  bool started = false;
  bool stopped = false;
};

void Server::Impl::accept() {
  acceptor->async_accept(net::make_strand(ioc), [this](boost::system::error_code ec, tcp::socket socket) {
    if (ec == net::error::operation_aborted || !acceptor->is_open()) return;
    if (ec) {  // out of descriptors, say: try again shortly instead of spinning
      core.log("serve: accept failed: " + ec.message());
      retry->expires_after(std::chrono::milliseconds(100));
      retry->async_wait([this](boost::system::error_code e) {
        if (!e && acceptor->is_open()) accept();
      });
      return;
    }
    {
      boost::system::error_code ignored;
      socket.set_option(tcp::no_delay(true), ignored);  // a reply is one small frame: no Nagle delay
      // A bounded kernel buffer: a client that stops reading shows as a stalled
      // write in a second, not after the megabytes autotuning would allow.
      if (options.send_buffer_bytes > 0)
        socket.set_option(net::socket_base::send_buffer_size(static_cast<int>(options.send_buffer_bytes)), ignored);
      const bool over = ctx.connections.fetch_add(1) >= options.max_connections;
      detail::ConnectionSlot slot(&ctx.connections);
      std::make_shared<detail::HttpSession>(std::move(socket), ctx, std::move(slot), over)->start();
    }
    accept();
  });
}

Server::Server(Options options) : impl_(std::make_unique<Impl>(std::move(options))) {}

Server::~Server() { stop(); }

void Server::add_method(std::string name, Access access, Handler handler) {
  if (impl_->started) throw std::logic_error("serve: add_method after start()");
  impl_->core.add_method(std::move(name), access, std::move(handler));
}

void Server::add_topic(std::string name, Delivery delivery) {
  if (impl_->started) throw std::logic_error("serve: add_topic after start()");
  impl_->core.add_topic(std::move(name), delivery);
}

// Like the methods, the callbacks are set before the threads that call them start.
void Server::on_disconnect(std::function<void(SessionId)> fn) {
  if (impl_->started) throw std::logic_error("serve: on_disconnect after start()");
  impl_->core.on_disconnect(std::move(fn));
}

void Server::on_control_lost(std::function<void(SessionId, ControlLoss)> fn) {
  if (impl_->started) throw std::logic_error("serve: on_control_lost after start()");
  impl_->core.on_control_lost(std::move(fn));
}

void Server::start() {
  Impl& m = *impl_;
  if (m.started) throw std::logic_error("serve: start() twice");
  const tcp::endpoint at(net::ip::make_address(m.address.host), m.address.port);
  boost::system::error_code ec;
  m.acceptor.emplace(net::make_strand(m.ioc));
  m.acceptor->open(at.protocol(), ec);
  if (!ec) m.acceptor->set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) m.acceptor->bind(at, ec);
  if (!ec) m.acceptor->listen(net::socket_base::max_listen_connections, ec);
  if (ec) throw ConfigError(fmt::format("serve: cannot listen on {}: {}", m.options.listen, ec.message()));
  m.retry.emplace(m.acceptor->get_executor());
  m.port = m.acceptor->local_endpoint().port();
  m.started = true;
  m.work.emplace(m.ioc.get_executor());
  m.accept();
  for (int i = 0; i < m.options.threads; ++i) {
    m.threads.emplace_back([&m] {
      on_server_thread = true;
      for (;;) {
        try {
          m.ioc.run();
          return;
        } catch (const std::exception& e) {
          m.core.log(fmt::format("serve: a server thread caught: {}", e.what()));
        }
      }
    });
  }
  m.core.log(fmt::format("serve: listening on {}:{}{}", m.address.host, m.port, m.ctx.token.empty() ? "" : " (token required)"));
}

void Server::stop() {
  Impl& m = *impl_;
  if (!m.started || m.stopped) return;
  if (on_server_thread) throw std::logic_error("serve: stop() called from a handler or callback (a server thread)");
  m.stopped = true;
  net::post(m.acceptor->get_executor(), [&m] {
    boost::system::error_code ignored;
    m.acceptor->close(ignored);
    m.retry->cancel();
  });
  for (const auto& s : m.core.sessions()) s->shutdown();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (!m.core.sessions().empty() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  m.work.reset();
  m.ioc.stop();
  for (std::thread& t : m.threads) t.join();
  for (const auto& s : m.core.sessions()) m.core.close(*s, "the server stopped");
  m.core.log("serve: stopped");
}

std::uint16_t Server::port() const { return impl_->port; }

void Server::publish(std::string_view topic, std::string_view params_json) { impl_->core.publish(topic, params_json); }

std::optional<SessionId> Server::control_holder() const {
  const SessionId h = impl_->core.holder();
  return h != 0 ? std::optional<SessionId>(h) : std::nullopt;
}

Stats Server::stats() const {
  const Impl& m = *impl_;
  const auto& c = *m.core.counters();
  Stats s;
  s.sessions = m.core.sessions().size();
  s.accepted = m.ctx.accepted.load();
  s.refused_limit = m.ctx.refused_limit.load();
  s.refused_auth = m.ctx.refused_auth.load();
  s.calls = m.core.calls();
  s.notifications = c.notifications.load();
  s.dropped = c.dropped.load();
  s.disconnected_slow = c.aborted.load();
  return s;
}

}  // namespace lindelta::serve
