// Real-time set-up of the calling thread: lock memory, pre-fault the stack,
// SCHED_FIFO when permitted. Failures are warnings for the caller to print,
// not errors: the loop still runs, with worse latency.
#pragma once
#include <string>
#include <vector>

namespace lindelta::rt {

struct RealtimeReport {
  bool memory_locked = false;
  bool fifo = false;
  int priority = 0;
  std::vector<std::string> warnings;
};

RealtimeReport make_thread_realtime(int fifo_priority);

}  // namespace lindelta::rt
