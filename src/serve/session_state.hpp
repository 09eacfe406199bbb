// What the dispatcher knows of one client, and one unanswered call of it.
#pragma once
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "lindelta/serve/call.hpp"
#include "outbox.hpp"

namespace lindelta::serve::detail {

struct SessionState {
  SessionId id = 0;
  bool read_only = false;
  std::string peer;  // "127.0.0.1:40112", for the log
  std::shared_ptr<Outbox> out;
  std::function<void()> shutdown;  // the server stops: flush, then close (any thread)
  const std::atomic<SessionId>* holder = nullptr;  // the server's control holder (0: nobody)
  // Guarded by the dispatcher's lock, like everything a handler touches.
  std::vector<std::function<void()>> at_disconnect;
  bool ended = false;
};

// The answer to one call. The first send wins; destroyed unanswered, it
// answers -32603. A notification's Pending (empty id) sends nothing.
struct Pending {
  Pending(std::shared_ptr<Outbox> out, std::string id, std::string method);
  ~Pending();
  Pending(const Pending&) = delete;
  Pending& operator=(const Pending&) = delete;
  bool send_result(std::string_view result_json);
  bool send_error(int code, std::string_view message, std::string_view data_json);

  const std::shared_ptr<Outbox> out;
  const std::string id;
  const std::string method;
  std::atomic<bool> answered{false};

 private:
  bool send(std::string frame);
};

}  // namespace lindelta::serve::detail
