// The dispatcher and its checks without a network: messages go into
// detail::Core, replies are read back from the client's Outbox.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include <nlohmann/json.hpp>

#include "core.hpp"
#include "params_node.hpp"

namespace lindelta::serve {
namespace {

using detail::Clock;
using Json = nlohmann::json;

struct Client {
  explicit Client(detail::Core& core, bool read_only = false, detail::OutboxLimits limits = {})
      : out(std::make_shared<detail::Outbox>(limits, core.counters(), [] {}, [this](const std::string&) { ++aborts; })),
        state(core.open(read_only, "test", out)),
        core_(core) {}
  // The next message sent to this client, parsed; null if none.
  Json next() {
    const auto text = out->next(Clock::now());
    return text ? Json::parse(*text) : Json();
  }
  Json call(const std::string& message) {
    core_.handle(*state, message);
    return next();
  }
  std::shared_ptr<detail::Outbox> out;
  std::shared_ptr<detail::SessionState> state;
  int aborts = 0;

 private:
  detail::Core& core_;
};

struct ServeCore : ::testing::Test {
  ServeCore() : core(8, [](std::string_view) {}) {
    core.add_method("echo", Access::read, [](Call& c) { c.reply(c.params().text()); });
    core.add_method("move", Access::motion, [](Call& c) { c.reply(R"({"id":1})"); });
    core.add_method("stop", Access::command, [](Call& c) { c.reply("{}"); });
    core.add_method("fail", Access::read, [](Call&) { throw AppError(17, "not homed", R"({"axis":2})"); });
    core.add_method("crash", Access::read, [](Call&) { throw std::runtime_error("boom"); });
    core.add_method("quiet", Access::read, [](Call&) {});
    core.add_method("typed", Access::read, [](Call& c) { c.reply(std::to_string(c.params().number("x", {0, 1}))); });
    core.add_topic("motion", Delivery::sampled);
    core.add_topic("state", Delivery::every);
  }
  detail::Core core;
};

int error_code(const Json& reply) { return reply.at("error").at("code").get<int>(); }

std::string request(const std::string& method, const std::string& params = "{}", int id = 1) {
  return R"({"jsonrpc":"2.0","id":)" + std::to_string(id) + R"(,"method":")" + method + R"(","params":)" + params + "}";
}

TEST_F(ServeCore, MalformedJsonIsAParseErrorWithNullId) {
  Client c(core);
  for (const char* bad : {"", "{", "{\"jsonrpc\":\"2.0\",", "nul", "[1,]", "{\"a\":NaN}", "{\"a\":Infinity}", "{\"a\":1e999}"}) {
    const Json r = c.call(bad);
    EXPECT_EQ(error_code(r), code::parse_error) << bad;
    EXPECT_TRUE(r.at("id").is_null()) << bad;
  }
}

TEST_F(ServeCore, NestingDeeperThanTheLimitIsRefused) {
  Client c(core);
  EXPECT_EQ(error_code(c.call(std::string(100, '[') + std::string(100, ']'))), code::parse_error);
}

TEST_F(ServeCore, InvalidRequestsNameWhatIsWrong) {
  Client c(core);
  const std::pair<const char*, const char*> cases[] = {
      {R"([])", "batches"},
      {R"([{"jsonrpc":"2.0","method":"echo","id":1}])", "batches"},
      {R"(42)", "JSON object"},
      {R"({"method":"echo","id":1})", "jsonrpc"},
      {R"({"jsonrpc":"1.0","method":"echo","id":1})", "jsonrpc"},
      {R"({"jsonrpc":"2.0","method":5,"id":1})", "method"},
      {R"({"jsonrpc":"2.0","id":1})", "method"},
      {R"({"jsonrpc":"2.0","method":"echo","id":{}})", "id"},
      {R"({"jsonrpc":"2.0","method":"echo","id":1,"params":"x"})", "params"},
      {R"({"jsonrpc":"2.0","method":"echo","id":1,"params":null})", "params"},
  };
  for (const auto& [text, word] : cases) {
    const Json r = c.call(text);
    EXPECT_EQ(error_code(r), code::invalid_request) << text;
    EXPECT_NE(r["error"]["message"].get<std::string>().find(word), std::string::npos) << text << " " << r.dump();
  }
  // A valid id is sent back even when the rest is wrong.
  EXPECT_EQ(c.call(R"({"jsonrpc":"2.0","method":5,"id":"a"})")["id"], "a");
}

TEST_F(ServeCore, RepliesCarryTheIdAsItCame) {
  Client c(core);
  EXPECT_EQ(c.call(R"({"jsonrpc":"2.0","method":"echo","id":"x-1","params":{"a":1}})"),
            Json::parse(R"({"jsonrpc":"2.0","id":"x-1","result":{"a":1}})"));
  EXPECT_EQ(c.call(R"({"jsonrpc":"2.0","method":"echo","id":123456789012})")["id"], 123456789012);
  EXPECT_TRUE(c.call(R"({"jsonrpc":"2.0","method":"echo","id":null})")["id"].is_null());
  EXPECT_EQ(c.call(R"({"jsonrpc":"2.0","method":"echo","id":7})")["result"], Json::object());
}

TEST_F(ServeCore, UnknownMethodAndPositionalParams) {
  Client c(core);
  const Json r = c.call(R"({"jsonrpc":"2.0","method":"fly","id":1})");
  EXPECT_EQ(error_code(r), code::method_not_found);
  EXPECT_EQ(r["error"]["data"]["method"], "fly");
  EXPECT_EQ(error_code(c.call(R"({"jsonrpc":"2.0","method":"echo","id":1,"params":[1,2]})")), code::invalid_params);
}

TEST_F(ServeCore, NotificationsGetNoReplyEvenWhenTheyFail) {
  Client c(core);
  for (const char* n : {R"({"jsonrpc":"2.0","method":"echo"})", R"({"jsonrpc":"2.0","method":"fly"})",
                        R"({"jsonrpc":"2.0","method":"fail"})", R"({"jsonrpc":"2.0","method":"crash"})",
                        R"({"jsonrpc":"2.0","method":"typed","params":{"x":5}})", R"({"jsonrpc":"2.0","method":"quiet"})"}) {
    core.handle(*c.state, n);
    EXPECT_TRUE(c.next().is_null()) << n;
  }
}

TEST_F(ServeCore, HandlerErrors) {
  Client c(core);
  Json r = c.call(R"({"jsonrpc":"2.0","method":"fail","id":1})");
  EXPECT_EQ(r["error"], Json::parse(R"({"code":17,"message":"not homed","data":{"axis":2}})"));
  r = c.call(R"({"jsonrpc":"2.0","method":"crash","id":2})");
  EXPECT_EQ(error_code(r), code::internal_error);
  EXPECT_NE(r["error"]["message"].get<std::string>().find("boom"), std::string::npos);
  r = c.call(R"({"jsonrpc":"2.0","method":"quiet","id":3})");
  EXPECT_EQ(error_code(r), code::internal_error);
  EXPECT_EQ(r["id"], 3);
  r = c.call(R"({"jsonrpc":"2.0","method":"typed","id":4,"params":{"x":"1"}})");
  EXPECT_EQ(error_code(r), code::invalid_params);
  EXPECT_EQ(r["error"]["data"]["param"], "x");
  EXPECT_THROW(AppError(0, "x"), std::invalid_argument);
  EXPECT_THROW(AppError(-32000, "x"), std::invalid_argument);
}

TEST_F(ServeCore, DeferredRepliesFromAnotherThreadFirstOneWins) {
  std::optional<Responder> kept;
  core.add_method("plan", Access::read, [&](Call& c) { kept = c.later(); });
  Client c(core);
  core.handle(*c.state, R"({"jsonrpc":"2.0","method":"plan","id":9})");
  EXPECT_TRUE(c.next().is_null());
  EXPECT_EQ(c.out->pending_calls.load(), 1u);
  bool first = false, second = true;
  std::thread([&] {
    first = kept->reply(R"({"planned":true})");
    second = kept->fail(5, "late");
  }).join();
  EXPECT_TRUE(first);
  EXPECT_FALSE(second);
  EXPECT_EQ(c.next()["result"]["planned"], true);
  EXPECT_EQ(c.out->pending_calls.load(), 0u);
  kept.reset();  // answered: nothing more is sent
  EXPECT_TRUE(c.next().is_null());
}

TEST_F(ServeCore, AResponderDroppedUnansweredAnswersInternalError) {
  std::optional<Responder> kept;
  core.add_method("plan", Access::read, [&](Call& c) { kept = c.later(); });
  Client c(core);
  core.handle(*c.state, R"({"jsonrpc":"2.0","method":"plan","id":9})");
  kept.reset();
  EXPECT_EQ(error_code(c.next()), code::internal_error);
}

TEST_F(ServeCore, InvalidResultTextBecomesInternalError) {
  core.add_method("bad", Access::read, [](Call& c) { c.reply("{oops"); });
  Client c(core);
  EXPECT_EQ(error_code(c.call(R"({"jsonrpc":"2.0","method":"bad","id":1})")), code::internal_error);
}

TEST_F(ServeCore, PendingCallsAreBounded) {
  std::vector<Responder> kept;
  core.add_method("plan", Access::read, [&](Call& c) { kept.push_back(c.later()); });
  Client c(core);
  for (int i = 0; i < 8; ++i) core.handle(*c.state, R"({"jsonrpc":"2.0","method":"plan","id":1})");
  EXPECT_TRUE(c.next().is_null());
  EXPECT_EQ(error_code(c.call(R"({"jsonrpc":"2.0","method":"plan","id":2})")), code::too_many_calls);
  kept.front().reply();
  EXPECT_EQ(c.next()["id"], 1);
  core.handle(*c.state, R"({"jsonrpc":"2.0","method":"plan","id":3})");  // room again
  EXPECT_TRUE(c.next().is_null());
  EXPECT_EQ(kept.size(), 9u);
}

TEST_F(ServeCore, ReadOnlyClientsMayOnlyRead) {
  Client ro(core, true);
  EXPECT_EQ(ro.call(R"({"jsonrpc":"2.0","method":"echo","id":1})")["result"], Json::object());
  for (const char* m : {"move", "stop", "control"})
    EXPECT_EQ(error_code(ro.call(request(m, m == std::string("control") ? R"({"take":true})" : "{}"))), code::read_only) << m;
}

TEST_F(ServeCore, ControlIsHeldByOneClient) {
  std::vector<std::pair<SessionId, ControlLoss>> lost;
  std::vector<SessionId> gone;
  core.on_control_lost([&](SessionId s, ControlLoss why) { lost.emplace_back(s, why); });
  core.on_disconnect([&](SessionId s) { gone.push_back(s); });
  core.add_method("jog", Access::motion, [&](Call& c) {
    c.at_disconnect([&gone] { gone.push_back(1000); });
    c.reply();
  });
  Client a(core), b(core);
  EXPECT_EQ(core.holder(), 0u);
  EXPECT_EQ(a.call(request("move"))["result"]["id"], 1);  // implicit take
  EXPECT_EQ(core.holder(), a.state->id);
  Json r = b.call(request("move"));
  EXPECT_EQ(error_code(r), code::control_held);
  EXPECT_EQ(r["error"]["data"]["holder"], a.state->id);
  EXPECT_EQ(error_code(b.call(request("control", R"({"take":true})"))), code::control_held);
  EXPECT_EQ(b.call(request("stop"))["result"], Json::object());  // stop from anyone with the token
  EXPECT_EQ(b.call(request("control", R"({"take":false})"))["result"]["control"], false);  // not b's to release
  EXPECT_EQ(core.holder(), a.state->id);
  EXPECT_EQ(a.call(request("control", R"({"take":false})"))["result"]["control"], false);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0], std::make_pair(a.state->id, ControlLoss::released));
  EXPECT_EQ(b.call(request("control", R"({"take":true})"))["result"]["control"], true);
  EXPECT_EQ(b.call(request("jog"))["result"], nullptr);
  EXPECT_EQ(error_code(a.call(request("jog"))), code::control_held);
  EXPECT_EQ(error_code(b.call(request("control", R"({"take":"yes"})"))), code::invalid_params);
  core.close(*b.state, "test");
  core.close(*b.state, "twice: nothing more");
  ASSERT_EQ(lost.size(), 2u);
  EXPECT_EQ(lost[1], std::make_pair(b.state->id, ControlLoss::disconnected));
  EXPECT_EQ(gone, (std::vector<SessionId>{1000, b.state->id}));
  EXPECT_EQ(core.holder(), 0u);
  EXPECT_EQ(a.call(request("move"))["result"]["id"], 1);
}

TEST_F(ServeCore, SubscriptionsChooseWhatArrives) {
  Client a(core), b(core);
  EXPECT_EQ(a.call(request("subscribe", R"({"topics":["state"]})"))["result"], Json::parse(R"({"topics":["state"],"rate":null})"));
  Json r = b.call(request("subscribe", R"({"topics":["state","wind"]})"));
  EXPECT_EQ(error_code(r), code::invalid_params);
  EXPECT_EQ(r["error"]["data"]["param"], "topics[1]");
  EXPECT_EQ(error_code(b.call(request("subscribe", R"({"topics":["motion"],"rate":0})"))), code::invalid_params);
  EXPECT_EQ(error_code(b.call(request("subscribe", R"({"topics":["motion"],"rat":5})"))), code::invalid_params);
  EXPECT_EQ(b.call(request("subscribe", R"({"topics":["motion"],"rate":250})"))["result"]["rate"], 250.0);
  core.publish("state", R"({"state":"standby"})");
  core.publish("motion", R"({"x":1})");
  EXPECT_EQ(a.next(), Json::parse(R"({"jsonrpc":"2.0","method":"state","params":{"state":"standby"}})"));
  EXPECT_TRUE(a.next().is_null());
  EXPECT_EQ(b.next()["method"], "motion");
  EXPECT_TRUE(b.next().is_null());
  EXPECT_THROW(core.publish("wind", "{}"), std::invalid_argument);
  EXPECT_THROW(core.publish("state", "{oops"), std::invalid_argument);
  EXPECT_EQ(b.call(request("session"))["result"]["topics"], Json::parse(R"(["motion"])"));
}

TEST_F(ServeCore, MethodNamesAreChecked) {
  EXPECT_THROW(core.add_method("subscribe", Access::read, [](Call&) {}), std::invalid_argument);
  EXPECT_THROW(core.add_method("echo", Access::read, [](Call&) {}), std::invalid_argument);
  EXPECT_THROW(core.add_method("rpc.x", Access::read, [](Call&) {}), std::invalid_argument);
  EXPECT_THROW(core.add_topic("state", Delivery::every), std::invalid_argument);
}

}  // namespace
}  // namespace lindelta::serve
