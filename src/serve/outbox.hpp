// One client's outgoing messages: a bounded queue between the threads that
// reply and publish and the one write in flight on the client's socket.
// Replies and `every` notifications are never dropped: when they do not fit
// (max_bytes) or the write in flight has not finished within `stall`, the
// client is aborted (disconnected). Sampled notifications are rate-limited
// per topic and, past max_samples, the oldest queued one is dropped and counted.
#pragma once
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace lindelta::serve::detail {

using Clock = std::chrono::steady_clock;
using Text = std::shared_ptr<const std::string>;

struct OutboxLimits {
  std::size_t max_samples = 64;
  std::size_t max_bytes = 4 << 20;
  Clock::duration stall = std::chrono::seconds(5);
};

struct OutboxCounters {  // shared by all outboxes of a server
  std::atomic<std::uint64_t> notifications{0};
  std::atomic<std::uint64_t> dropped{0};
  std::atomic<std::uint64_t> aborted{0};
};

class Outbox {
 public:
  // kick(): start the writer (posts to the socket's thread; called with no
  // lock held). abort(why): disconnect the client; called at most once.
  Outbox(OutboxLimits limits, std::shared_ptr<OutboxCounters> counters, std::function<void()> kick,
         std::function<void(const std::string&)> abort);

  // A reply or an `every` notification. False if closed or just aborted.
  bool push(Text text, Clock::time_point now);
  // A notification of `topic`: ignored unless subscribed; sampled at most at the rate.
  void offer(std::size_t topic, bool sampled, const Text& text, Clock::time_point now);
  // Replaces the subscription; rate_hz <= 0: no limit.
  void subscribe(std::vector<std::size_t> topics, double rate_hz);
  std::vector<std::size_t> topics() const;
  double rate() const;

  // The writer: the next message to write (null: empty, the writer stops
  // until the next kick). Calling it again means the previous write finished.
  Text next(Clock::time_point now);
  void seal();   // nothing more is queued; what is queued still goes out
  bool sealed() const;
  void close();  // nothing more is queued or written
  bool closed() const;
  bool writing() const;  // a writer is running or kicked
  std::uint64_t dropped() const;
  std::size_t queued() const;

  std::atomic<std::size_t> pending_calls{0};  // calls not answered yet

 private:
  struct Item {
    Text text;
    bool sampled;
  };
  enum class Then { nothing, kick, abort };
  Then enqueue(Text text, bool sampled, Clock::time_point now);  // with mu_ held
  void act(Then then, const char* why);
  bool due(std::size_t topic, Clock::time_point now);            // with mu_ held
  void drop_oldest_sample();                                      // with mu_ held

  const OutboxLimits limits_;
  const std::shared_ptr<OutboxCounters> counters_;
  const std::function<void()> kick_;
  const std::function<void(const std::string&)> abort_;
  mutable std::mutex mu_;
  std::deque<Item> queue_;
  std::size_t samples_ = 0;
  std::size_t bytes_ = 0;
  bool writing_ = false;
  bool sealed_ = false;
  bool closed_ = false;
  Clock::time_point write_since_{};
  std::uint64_t dropped_ = 0;
  std::vector<std::size_t> topics_;
  std::vector<Clock::time_point> next_due_;  // per topic index
  Clock::duration period_{0};
};

}  // namespace lindelta::serve::detail
