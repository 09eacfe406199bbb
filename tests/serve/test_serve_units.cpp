// The parts of the server with no dispatcher: Params, the Outbox's bounds and
// rates, the listen address, the token and the static-file paths.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "lindelta/serve/errors.hpp"
#include "listen_address.hpp"
#include "outbox.hpp"
#include "params_node.hpp"
#include "static_files.hpp"
#include "token.hpp"

namespace lindelta::serve {
namespace {

using detail::Clock;
namespace fs = std::filesystem;

std::string bad_param(const std::function<void()>& f) {
  try {
    f();
  } catch (const BadParams& e) {
    return std::string(e.what());
  }
  return "no error";
}

TEST(ServeParams, EachGetterNamesTheParameterItRefuses) {
  const Params p = Params::parse(R"({"x":0.5,"i":3,"f":2.5,"b":true,"s":"hi","v":[1,2,"3"],"w":[1,2],"o":{"k":"no"},"n":null})");
  EXPECT_DOUBLE_EQ(p.number("x", {0, 1}), 0.5);
  EXPECT_EQ(bad_param([&] { p.number("x", {0, 0.4}); }), "x: must be in [0, 0.4], got 0.5");
  EXPECT_EQ(bad_param([&] { p.number("s"); }), "s: must be a number, got a string");
  EXPECT_EQ(bad_param([&] { p.number("missing"); }), "missing: is missing");
  EXPECT_EQ(bad_param([&] { p.number("n"); }), "n: is missing");
  EXPECT_DOUBLE_EQ(p.number_or("n", 7), 7);
  EXPECT_EQ(p.integer("i", 0, 5), 3);
  EXPECT_EQ(bad_param([&] { p.integer("f", 0, 5); }), "f: must be a whole number, got 2.5");
  EXPECT_EQ(bad_param([&] { p.integer("i", 4, 5); }), "i: must be in [4, 5], got 3");
  EXPECT_TRUE(p.boolean("b"));
  EXPECT_EQ(bad_param([&] { p.boolean("i"); }), "i: must be true or false, got a number");
  EXPECT_EQ(p.string("s"), "hi");
  EXPECT_EQ(bad_param([&] { p.vec3("v"); }), "v[2]: must be a number, got a string");
  EXPECT_EQ(bad_param([&] { p.vec3("w"); }), "w: must be an array of 3 numbers [x, y, z], got 2 elements");
  EXPECT_EQ(p.numbers("w"), (std::vector<double>{1, 2}));
  EXPECT_EQ(bad_param([&] { p.object("o").number("k"); }), "o.k: must be a number, got a string");
  EXPECT_EQ(bad_param([&] { p.strings("v"); }), "v[0]: must be a string, got a number");
  EXPECT_EQ(bad_param([&] { p.only({"x", "i"}); }), "b: is not a parameter of this method");
  EXPECT_EQ(bad_param([] { Params::parse("[1]"); }), "params: must be an object (parameters by name)");
}

TEST(ServeParams, NonFiniteNumbersAreRefused) {
  // JSON has no NaN or infinity (the parser refuses them); a value made
  // otherwise still meets the check.
  auto doc = std::make_shared<const Json>(Json{{"x", std::nan("")}, {"y", INFINITY}});
  const Params p(std::make_shared<const Params::Node>(Params::Node{doc, doc.get()}), "");
  EXPECT_EQ(bad_param([&] { p.number("x"); }), "x: must be finite");
  EXPECT_EQ(bad_param([&] { p.number("y"); }), "y: must be finite");
}

struct Box {
  explicit Box(detail::OutboxLimits limits)
      : out(limits, std::make_shared<detail::OutboxCounters>(), [this] { ++kicks; }, [this](const std::string&) { ++aborts; }) {}
  static detail::Text text(std::size_t n) { return std::make_shared<const std::string>(n, 'x'); }
  int kicks = 0, aborts = 0;
  detail::Outbox out;
};

TEST(ServeOutbox, SampledTopicsArriveAtTheSubscribedRate) {
  Box b({});
  b.out.subscribe({0}, 250);
  const auto t0 = Clock::now();
  int passed = 0;
  for (int k = 0; k < 10000; ++k) {  // 10 s at 1 kHz with ±0.3 ms jitter
    const auto jitter = std::chrono::microseconds((k * 7919) % 600 - 300);
    b.out.offer(0, true, Box::text(10), t0 + std::chrono::milliseconds(k) + jitter);
    while (b.out.next(t0)) ++passed;
  }
  EXPECT_NEAR(passed, 2500, 3);
  Box same({});
  same.out.subscribe({0}, 250);
  passed = 0;
  for (int k = 0; k < 2500; ++k) {  // published at the subscribed rate, jittered: every sample passes
    const auto jitter = std::chrono::microseconds((k * 7919) % 1000 - 500);
    same.out.offer(0, true, Box::text(10), t0 + std::chrono::microseconds(4000 * k) + jitter);
    while (same.out.next(t0)) ++passed;
  }
  EXPECT_EQ(passed, 2500);
  Box stalls({});
  stalls.out.subscribe({0}, 250);
  passed = 0;
  for (int k = 0; k < 10000; ++k) {  // 1 kHz, but every 200 ms the publisher stalls 40 ms, then bursts
    const int late = k >= 200 && k % 200 < 40 ? 40 - k % 200 : 0;
    stalls.out.offer(0, true, Box::text(10), t0 + std::chrono::milliseconds(k + late));
    while (stalls.out.next(t0)) ++passed;
  }
  EXPECT_NEAR(passed, 2500, 5);
}

TEST(ServeOutbox, AClientThatDoesNotReadLosesOldSamplesNotEvents) {
  Box b({.max_samples = 4, .max_bytes = 1000, .stall = std::chrono::hours(1)});
  b.out.subscribe({0, 1}, 0);
  const auto now = Clock::now();
  for (int k = 0; k < 10; ++k) b.out.offer(0, true, std::make_shared<const std::string>(std::to_string(k)), now);
  b.out.offer(1, false, Box::text(3), now);
  EXPECT_EQ(b.kicks, 1);
  EXPECT_EQ(b.out.dropped(), 6u);
  std::vector<std::string> got;
  while (auto t = b.out.next(now)) got.push_back(*t);
  EXPECT_EQ(got, (std::vector<std::string>{"6", "7", "8", "9", "xxx"}));  // the newest samples, then the event
  EXPECT_EQ(b.aborts, 0);
}

TEST(ServeOutbox, EventsThatDoNotFitDisconnectTheClient) {
  Box b({.max_samples = 4, .max_bytes = 100, .stall = std::chrono::hours(1)});
  const auto now = Clock::now();
  for (int k = 0; k < 9; ++k) EXPECT_TRUE(b.out.push(Box::text(10), now));
  EXPECT_TRUE(b.out.push(Box::text(10), now));   // 100 bytes: full, still whole
  EXPECT_FALSE(b.out.push(Box::text(1), now));   // one more: the client is cut off
  EXPECT_EQ(b.aborts, 1);
  EXPECT_FALSE(b.out.push(Box::text(1), now));   // closed: once
  EXPECT_EQ(b.aborts, 1);
  EXPECT_EQ(b.out.next(now), nullptr);
}

TEST(ServeOutbox, AWriteThatStallsDisconnectsTheClient) {
  Box b({.max_samples = 4, .max_bytes = 1000, .stall = std::chrono::seconds(1)});
  const auto t0 = Clock::now();
  EXPECT_TRUE(b.out.push(Box::text(1), t0));
  ASSERT_NE(b.out.next(t0), nullptr);  // in flight, never finishes
  EXPECT_TRUE(b.out.push(Box::text(1), t0 + std::chrono::milliseconds(900)));
  EXPECT_FALSE(b.out.push(Box::text(1), t0 + std::chrono::milliseconds(1100)));
  EXPECT_EQ(b.aborts, 1);
}

TEST(ServeListen, LoopbackOrNot) {
  EXPECT_TRUE(detail::parse_listen("127.0.0.1:7470").loopback);
  EXPECT_TRUE(detail::parse_listen("127.0.0.2:1").loopback);
  EXPECT_TRUE(detail::parse_listen("localhost:0").loopback);
  EXPECT_TRUE(detail::parse_listen("[::1]:7470").loopback);
  EXPECT_FALSE(detail::parse_listen("0.0.0.0:7470").loopback);
  EXPECT_FALSE(detail::parse_listen("192.0.2.1:7470").loopback);
  EXPECT_FALSE(detail::parse_listen("[::]:7470").loopback);
  EXPECT_EQ(detail::parse_listen("10.1.2.3:80").port, 80);
  for (const char* bad : {"7470", "127.0.0.1:", "127.0.0.1:70000", "127.0.0.1:-1", "robot:7470", "127.0.0.1:74x"})
    EXPECT_THROW(detail::parse_listen(bad), ConfigError) << bad;
}

TEST(ServeToken, HeaderOrQuery) {
  const std::string t = "0123456789abcdef";
  using detail::TokenCheck;
  EXPECT_EQ(detail::check_token(t, "Bearer 0123456789abcdef", "/rpc"), TokenCheck::right);
  EXPECT_EQ(detail::check_token(t, "Bearer 0123456789abcdeF", "/rpc"), TokenCheck::wrong);
  EXPECT_EQ(detail::check_token(t, "Basic 0123456789abcdef", "/rpc"), TokenCheck::wrong);
  EXPECT_EQ(detail::check_token(t, "", "/rpc"), TokenCheck::absent);
  EXPECT_EQ(detail::check_token(t, "", "/rpc?a=1&token=0123456789abcdef"), TokenCheck::right);
  EXPECT_EQ(detail::check_token(t, "", "/rpc?token=0123456789abcde%66"), TokenCheck::right);
  EXPECT_EQ(detail::check_token(t, "", "/rpc?token=0123456789abcde"), TokenCheck::wrong);
  EXPECT_EQ(detail::check_token(t, "", "/rpc?token=%6"), TokenCheck::wrong);
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lindelta_serve_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(ServeToken, TheFileMustBePrivateAndLongEnough) {
  const fs::path d = scratch("token");
  const auto write = [&](const std::string& text, fs::perms perms) {
    const fs::path f = d / "token";
    std::ofstream(f) << text;
    fs::permissions(f, perms);
    return f.string();
  };
  EXPECT_EQ(detail::read_token_file(write("0123456789abcdef\n", fs::perms::owner_read)), "0123456789abcdef");
  EXPECT_THROW(detail::read_token_file(write("0123456789abcdef\n", fs::perms::owner_read | fs::perms::others_read)), ConfigError);
  EXPECT_THROW(detail::read_token_file(write("short\n", fs::perms::owner_read)), ConfigError);
  EXPECT_THROW(detail::read_token_file(write("0123456789 abcdef\n", fs::perms::owner_read)), ConfigError);
  EXPECT_THROW(detail::read_token_file((d / "absent").string()), ConfigError);
  fs::remove_all(d);
}

TEST(ServeStatic, OnlyRegularFilesUnderTheFolder) {
  const fs::path d = scratch("www");
  fs::create_directories(d / "www" / "js");
  std::ofstream(d / "www" / "index.html") << "<html>";
  std::ofstream(d / "www" / "js" / "app.js") << "1";
  std::ofstream(d / "secret.txt") << "secret";
  fs::create_symlink(d / "secret.txt", d / "www" / "leak.txt");
  const fs::path root = d / "www";
  const fs::path index = fs::canonical(root / "index.html");
  EXPECT_EQ(detail::static_file(root, "/"), index);
  EXPECT_EQ(detail::static_file(root, "/index.html?v=1"), index);
  EXPECT_EQ(detail::static_file(root, "/js/app.js"), fs::canonical(root / "js" / "app.js"));
  EXPECT_EQ(detail::static_file(root, "/%69ndex.html"), index);
  for (const char* bad : {"/../secret.txt", "/js/../../secret.txt", "/%2e%2e/secret.txt", "/..%2fsecret.txt", "/.%2e/secret.txt",
                          "/js/..", "/./index.html", "/..\\secret.txt", "/leak.txt", "/js", "/nope.html", "index.html",
                          "//etc/passwd", "/%00", "/%zz", "/js/"})
    EXPECT_EQ(detail::static_file(root, bad), std::nullopt) << bad;
  EXPECT_EQ(detail::static_file("", "/"), std::nullopt);
  EXPECT_EQ(detail::content_type("a/index.html"), "text/html; charset=utf-8");
  EXPECT_EQ(detail::content_type("app.js"), "text/javascript; charset=utf-8");
  EXPECT_EQ(detail::content_type("x.css"), "text/css; charset=utf-8");
  EXPECT_EQ(detail::content_type("x.bin"), "application/octet-stream");
  fs::remove_all(d);
}

}  // namespace
}  // namespace lindelta::serve
