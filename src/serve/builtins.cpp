// The server's own methods: subscribe, control, session.
#include <algorithm>

#include <fmt/format.h>

#include "core.hpp"

namespace lindelta::serve::detail {

std::string Core::topic_names() const {
  std::string names;
  for (const Topic& t : topics_) names += (names.empty() ? "" : ", ") + t.name;
  return names.empty() ? "none" : names;
}

// subscribe {topics: [names], rate?: Hz}: replaces this client's subscription.
void Core::builtin_subscribe(SessionState& s, Call& call) {
  const Params& p = call.params();
  p.only({"topics", "rate"});
  const std::vector<std::string> names = p.strings("topics");
  const double rate = p.has("rate") ? p.number("rate", {1.0, 10000.0}) : 0.0;
  std::vector<std::size_t> topics;
  Json chosen = Json::array();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto t = std::find_if(topics_.begin(), topics_.end(), [&](const Topic& x) { return x.name == names[i]; });
    if (t == topics_.end())
      throw BadParams(fmt::format("topics[{}]", i), fmt::format("unknown topic '{}' (topics: {})", names[i], topic_names()));
    const std::size_t index = static_cast<std::size_t>(t - topics_.begin());
    if (std::find(topics.begin(), topics.end(), index) != topics.end()) continue;
    topics.push_back(index);
    chosen.push_back(t->name);
  }
  s.out->subscribe(topics, rate);
  call.reply(Json{{"topics", chosen}, {"rate", rate > 0 ? Json(rate) : Json(nullptr)}}.dump());
}

// control {take: bool}: take or release control of the robot.
void Core::builtin_control(SessionState& s, Call& call) {
  const Params& p = call.params();
  p.only({"take"});
  const bool take = p.boolean("take");
  const SessionId holder = holder_.load();
  if (take) {
    if (holder != 0 && holder != s.id) {
      call.later().fail(code::control_held, fmt::format("control refused: it is held by client {}", holder),
                        Json{{"holder", holder}}.dump());
      return;
    }
    if (holder == 0) {
      holder_.store(s.id);
      log(fmt::format("serve: client {} took control", s.id));
    }
  } else if (holder == s.id) {
    release_control(s, ControlLoss::released);
  }
  call.reply(Json{{"control", holder_.load() == s.id}}.dump());
}

// session: what the server knows of this client.
void Core::builtin_session(SessionState& s, Call& call) {
  call.params().only({});
  Json topics = Json::array();
  for (std::size_t t : s.out->topics()) topics.push_back(topics_[t].name);
  const SessionId holder = holder_.load();
  const double rate = s.out->rate();
  call.reply(Json{{"id", s.id},
                  {"read_only", s.read_only},
                  {"control", holder == s.id},
                  {"holder", holder != 0 ? Json(holder) : Json(nullptr)},
                  {"topics", topics},
                  {"rate", rate > 0 ? Json(rate) : Json(nullptr)},
                  {"dropped", s.out->dropped()}}
                 .dump());
}

}  // namespace lindelta::serve::detail
