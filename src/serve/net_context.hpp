// What the HTTP and WebSocket sessions of one server share.
#pragma once
#include <atomic>
#include <cstdint>
#include <string>

#include "core.hpp"
#include "lindelta/serve/server.hpp"
#include "outbox.hpp"

namespace lindelta::serve::detail {

struct NetContext {
  const Options& options;
  Core& core;
  std::string token;  // empty: none required
  OutboxLimits limits;
  std::atomic<std::size_t> connections{0};
  std::atomic<std::uint64_t> accepted{0};
  std::atomic<std::uint64_t> refused_limit{0};
  std::atomic<std::uint64_t> refused_auth{0};
};

// One counted connection, released when the last session holding it ends.
class ConnectionSlot {
 public:
  ConnectionSlot() = default;
  explicit ConnectionSlot(std::atomic<std::size_t>* count) : count_(count) {}
  ConnectionSlot(ConnectionSlot&& o) noexcept : count_(o.count_) { o.count_ = nullptr; }
  ConnectionSlot& operator=(ConnectionSlot&&) = delete;
  ConnectionSlot(const ConnectionSlot&) = delete;
  ~ConnectionSlot() {
    if (count_) count_->fetch_sub(1);
  }

 private:
  std::atomic<std::size_t>* count_ = nullptr;
};

}  // namespace lindelta::serve::detail
