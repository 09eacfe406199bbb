// A server with fake methods for the Python client tests (test_serve.py) and
// the loopback benchmark (bench/serve/serve_bench.py): the real serve::Server,
// methods that exercise every path a handler can take, a motion publisher at
// --publish-hz and a record of the callbacks (method `events`).
//   serve_test_server [--listen H:P] [--static DIR] [--token-file F] [--read-only]
//     [--threads N] [--max-connections N] [--idle-ms N] [--stall-ms N]
//     [--max-samples N] [--max-bytes N] [--max-pending N] [--send-buffer N] [--publish-hz HZ]
// Prints "listening PORT" when ready; SIGTERM or SIGINT stops it (exit 0).
// A bad option or a server that cannot start: one line on stderr, exit 2.
#include <signal.h>
#include <time.h>

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include <fmt/format.h>

#include "lindelta/serve/server.hpp"

using namespace lindelta::serve;

namespace {

// Runs functions at their due time on its own thread: a handler's deferred reply.
class Later {
 public:
  using Clock = std::chrono::steady_clock;
  Later() : thread_([this] { run(); }) {}
  ~Later() {
    {
      std::lock_guard lock(mu_);
      done_ = true;
    }
    cv_.notify_one();
    thread_.join();
  }
  void after(std::chrono::milliseconds delay, std::function<void()> fn) {
    std::lock_guard lock(mu_);
    jobs_.emplace(Clock::now() + delay, std::move(fn));
    cv_.notify_one();
  }

 private:
  void run() {
    std::unique_lock lock(mu_);
    while (!done_) {
      if (jobs_.empty()) {
        cv_.wait(lock);
      } else if (jobs_.begin()->first > Clock::now()) {
        cv_.wait_until(lock, jobs_.begin()->first);
      } else {
        auto fn = std::move(jobs_.begin()->second);
        jobs_.erase(jobs_.begin());
        lock.unlock();
        fn();
        lock.lock();
      }
    }
  }
  std::mutex mu_;
  std::condition_variable cv_;
  std::multimap<Clock::time_point, std::function<void()>> jobs_;
  bool done_ = false;
  std::thread thread_;
};

struct Events {  // what the callbacks saw, as JSON array elements
  std::mutex mu;
  std::string items;
  void add(const std::string& item) {
    std::lock_guard lock(mu);
    items += (items.empty() ? "" : ",") + item;
  }
  std::string json() {
    std::lock_guard lock(mu);
    return "[" + items + "]";
  }
};

struct Args {
  Options options;
  double publish_hz = 0;
};

[[noreturn]] void usage_error(const std::string& why) {
  std::fprintf(stderr, "serve_test_server: %s\n", why.c_str());
  std::exit(2);
}

Args parse(int argc, char** argv) {
  Args a;
  a.options.listen = "127.0.0.1:0";
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--read-only") {
      a.options.read_only_without_token = true;
      continue;
    }
    if (i + 1 >= argc) usage_error(k + " needs a value");
    const std::string v = argv[++i];
    const auto n = [&] { return std::strtoull(v.c_str(), nullptr, 10); };
    if (k == "--listen") a.options.listen = v;
    else if (k == "--static") a.options.static_dir = v;
    else if (k == "--token-file") a.options.token_file = v;
    else if (k == "--threads") a.options.threads = static_cast<int>(n());
    else if (k == "--max-connections") a.options.max_connections = n();
    else if (k == "--idle-ms") a.options.idle_timeout = std::chrono::milliseconds(n());
    else if (k == "--stall-ms") a.options.stall_timeout = std::chrono::milliseconds(n());
    else if (k == "--max-samples") a.options.max_queued_samples = n();
    else if (k == "--max-bytes") a.options.max_queued_bytes = n();
    else if (k == "--max-pending") a.options.max_pending_calls = n();
    else if (k == "--send-buffer") a.options.send_buffer_bytes = n();
    else if (k == "--publish-hz") a.publish_hz = std::strtod(v.c_str(), nullptr);
    else usage_error("unknown option " + k);
  }
  return a;
}

void add_methods(Server& server, Later& later, Events& events) {
  server.add_method("echo", Access::read, [](Call& c) { c.reply(c.params().text()); });
  server.add_method("add", Access::read, [](Call& c) {
    c.params().only({"a", "b"});
    c.reply(fmt::format("{}", c.params().number("a") + c.params().number("b")));
  });
  server.add_method("typed", Access::read, [](Call& c) {
    const Params& p = c.params();
    p.only({"n", "i", "b", "s", "v", "o", "list"});
    const auto v = p.vec3("v", {-1, 1});
    const auto list = p.numbers("list", {0, 100});
    c.reply(fmt::format(R"({{"n":{},"i":{},"b":{},"s":"{}","v":[{},{},{}],"k":{},"list":{}}})", p.number_or("n", 0.5, {0, 1}),
                        p.integer("i", 0, 10), p.boolean_or("b", false), p.string_or("s", "x"), v[0], v[1], v[2],
                        p.object("o").number("k", {0, 1}), list.size()));
  });
  static std::atomic<int> next_job{1};
  server.add_method("move", Access::motion, [&later](Call& c) {
    c.params().only({"to"});
    c.params().vec3("to", {-1, 1});
    const int id = next_job++;
    later.after(std::chrono::milliseconds(2), [r = c.later(), id] { r.reply(fmt::format(R"({{"id":{}}})", id)); });
  });
  server.add_method("jog", Access::motion, [&events](Call& c) {
    const SessionId s = c.session();
    c.at_disconnect([&events, s] { events.add(fmt::format(R"({{"jog_stopped":{}}})", s)); });
    c.reply("{}");
  });
  server.add_method("stop", Access::command, [](Call& c) { c.reply("{}"); });
  server.add_method("status", Access::read, [&server](Call& c) {
    const auto h = server.control_holder();
    c.reply(fmt::format(R"({{"state":"standby","holder":{}}})", h ? std::to_string(*h) : "null"));
  });
  server.add_method("fail", Access::read, [](Call& c) {
    const auto code = c.params().integer("code", 1, 1000000);
    throw AppError(static_cast<int>(code), "failed as asked", fmt::format(R"({{"asked":{}}})", code));
  });
  server.add_method("crash", Access::read, [](Call&) { throw std::runtime_error("boom"); });
  server.add_method("noreply", Access::read, [](Call&) {});
  server.add_method("badreply", Access::read, [](Call& c) { c.reply("{not json"); });
  server.add_method("slow", Access::read, [&later](Call& c) {
    const auto ms = c.params().integer("ms", 0, 10000);
    later.after(std::chrono::milliseconds(ms), [r = c.later()] { r.reply("true"); });
  });
  server.add_method("emit", Access::command, [&server](Call& c) {
    const auto count = c.params().integer("count", 1, 1000000);
    const std::string pad(static_cast<std::size_t>(c.params().integer("pad", 0, 10000)), 'x');
    for (std::int64_t k = 0; k < count; ++k) server.publish("state", fmt::format(R"({{"seq":{},"pad":"{}"}})", k, pad));
    c.reply(std::to_string(count));
  });
  server.add_method("events", Access::read, [&events](Call& c) { c.reply(events.json()); });
  server.add_method("stats", Access::read, [&server](Call& c) {
    const Stats s = server.stats();
    c.reply(fmt::format(R"({{"sessions":{},"accepted":{},"refused_limit":{},"refused_auth":{},"calls":{},"notifications":{},"dropped":{},"disconnected_slow":{}}})",
                        s.sessions, s.accepted, s.refused_limit, s.refused_auth, s.calls, s.notifications, s.dropped, s.disconnected_slow));
  });
}

// Motion samples at `hz` on absolute deadlines, {"seq": n, "t": seconds}.
void publish_motion(Server& server, double hz, const std::atomic<bool>& stop) {
  const long period_ns = static_cast<long>(1e9 / hz);
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  const double t0 = static_cast<double>(next.tv_sec) + static_cast<double>(next.tv_nsec) * 1e-9;
  for (std::uint64_t seq = 0; !stop.load(); ++seq) {
    next.tv_nsec += period_ns;
    while (next.tv_nsec >= 1000000000L) {
      next.tv_nsec -= 1000000000L;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    const double t = static_cast<double>(next.tv_sec) + static_cast<double>(next.tv_nsec) * 1e-9 - t0;
    server.publish("motion", fmt::format(R"({{"seq":{},"t":{:.6f},"platform":{{"x":0.01,"y":-0.02,"z":-0.45}},"drives":[{{"position":0.1,"velocity":0.0,"torque":0.2}},{{"position":0.1,"velocity":0.0,"torque":0.2}},{{"position":0.1,"velocity":0.0,"torque":0.2}}]}})", seq, t));
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);  // every thread started below inherits the mask
  Events events;
  Later later;
  try {
    Server server(args.options);
    server.add_topic("motion", Delivery::sampled);
    server.add_topic("state", Delivery::every);
    server.add_topic("done", Delivery::every);
    add_methods(server, later, events);
    server.on_disconnect([&events](SessionId s) { events.add(fmt::format(R"({{"disconnect":{}}})", s)); });
    server.on_control_lost([&events](SessionId s, ControlLoss why) {
      events.add(fmt::format(R"({{"control_lost":{},"why":"{}"}})", s, why == ControlLoss::released ? "released" : "disconnected"));
    });
    server.start();
    std::printf("listening %u\n", static_cast<unsigned>(server.port()));
    std::fflush(stdout);
    std::atomic<bool> stop{false};
    std::thread publisher;
    if (args.publish_hz > 0) publisher = std::thread([&] { publish_motion(server, args.publish_hz, stop); });
    int sig = 0;
    sigwait(&signals, &sig);
    stop = true;
    if (publisher.joinable()) publisher.join();
    server.stop();
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
