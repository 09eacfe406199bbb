// What the server spends per call and per notification, without the socket:
// detail::Core parses, checks and dispatches one request, the handler
// replies, and the reply frame is taken off the client's outbox; a motion
// sample (~330 bytes) published to N subscribed clients.
#include <benchmark/benchmark.h>

#include "core.hpp"

namespace {

using namespace lindelta::serve;

struct Bench {
  detail::Core core{64, [](std::string_view) {}};
  std::vector<std::shared_ptr<detail::Outbox>> outs;
  std::vector<std::shared_ptr<detail::SessionState>> states;
  explicit Bench(int clients) {
    core.add_method("status", Access::read, [](Call& c) {
      c.reply(R"({"state":"standby","override":1.0,"queue":0,"platform":{"x":0.01,"y":-0.02,"z":-0.45}})");
    });
    core.add_method("move", Access::motion, [](Call& c) {
      const auto to = c.params().vec3("to", {-1, 1});
      c.reply(to[0] > 2 ? "null" : R"({"id":1})");
    });
    core.add_topic("motion", Delivery::sampled);
    for (int k = 0; k < clients; ++k) {
      outs.push_back(std::make_shared<detail::Outbox>(detail::OutboxLimits{}, core.counters(), [] {}, [](const std::string&) {}));
      states.push_back(core.open(false, "bench", outs.back()));
      outs.back()->subscribe({0}, 0);
    }
  }
};

void call(benchmark::State& state, const char* request) {
  Bench b(1);
  for (auto _ : state) {
    b.core.handle(*b.states[0], request);
    benchmark::DoNotOptimize(b.outs[0]->next(detail::Clock::now()));
  }
}

void BM_CallStatus(benchmark::State& s) { call(s, R"({"jsonrpc":"2.0","id":17,"method":"status"})"); }
void BM_CallMove(benchmark::State& s) { call(s, R"({"jsonrpc":"2.0","id":18,"method":"move","params":{"to":[0.1,-0.05,-0.5]}})"); }
void BM_CallMalformed(benchmark::State& s) { call(s, R"({"jsonrpc":"2.0","id":19,"method":"move","params":{"to":[0.1,)"); }

void BM_PublishMotion(benchmark::State& state) {
  Bench b(static_cast<int>(state.range(0)));
  const std::string sample =
      R"({"seq":123456,"t":12.345678,"platform":{"x":0.01,"y":-0.02,"z":-0.45},"drives":[{"position":0.1,"velocity":0.0,"torque":0.2},{"position":0.1,"velocity":0.0,"torque":0.2},{"position":0.1,"velocity":0.0,"torque":0.2}]})";
  for (auto _ : state) {
    b.core.publish("motion", sample);
    for (auto& o : b.outs) benchmark::DoNotOptimize(o->next(detail::Clock::now()));
  }
}

}  // namespace

BENCHMARK(BM_CallStatus);
BENCHMARK(BM_CallMove);
BENCHMARK(BM_CallMalformed);
BENCHMARK(BM_PublishMotion)->Arg(1)->Arg(4)->Arg(16);
