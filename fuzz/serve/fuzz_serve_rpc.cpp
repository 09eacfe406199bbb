// Any text as a client's message: every reply the dispatcher sends is one
// JSON-RPC 2.0 response (a result or an error with an integer code), a
// request with an id gets exactly one, and nothing crashes, hangs or leaks.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core.hpp"

using namespace lindelta::serve;

namespace {

detail::Core& core() {
  static detail::Core c(4, [](std::string_view) {});
  return c;
}

void add_methods(detail::Core& c) {
  c.add_method("move", Access::motion, [](Call& call) {
    const Params& p = call.params();
    p.only({"to", "payload", "profile"});
    (void)p.vec3("to", {-1, 1});
    (void)p.number_or("payload", 0, {0, 5});
    if (p.has("profile")) (void)p.object("profile").string("name");
    call.reply(p.text());
  });
  c.add_method("typed", Access::read, [](Call& call) {
    const Params& p = call.params();
    (void)p.integer("i", -5, 5);
    (void)p.boolean_or("b", false);
    (void)p.strings("s");
    (void)p.numbers("n", {0, 1});
    call.reply("true");
  });
  c.add_method("defer", Access::read, [](Call& call) { (void)call.later(); });
  c.add_topic("motion", Delivery::sampled);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static bool once = [] {
    add_methods(core());
    return true;
  }();
  (void)once;
  auto out = std::make_shared<detail::Outbox>(detail::OutboxLimits{}, core().counters(), [] {}, [](const std::string&) {});
  auto s = core().open(false, "fuzz", out);
  core().handle(*s, std::string_view(reinterpret_cast<const char*>(data), size));
  int replies = 0;
  while (auto text = out->next(detail::Clock::now())) {
    const auto j = detail::Json::parse(*text);  // throws (a crash here) if the server sent bad JSON
    const bool ok = j.at("jsonrpc") == "2.0" && j.contains("id") && (j.contains("result") != j.contains("error"));
    if (!ok || (j.contains("error") && !j["error"].at("code").is_number_integer())) std::abort();
    ++replies;
  }
  if (replies > 1) std::abort();
  core().close(*s, "fuzz");
  return 0;
}
