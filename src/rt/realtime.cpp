#include "lindelta/rt/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace lindelta::rt {

namespace {
// Touch a stack region so its pages are resident before the loop needs them.
[[gnu::noinline]] void prefault_stack() {
  volatile unsigned char buf[256 * 1024];
  for (std::size_t i = 0; i < sizeof(buf); i += 4096) buf[i] = 0;
}
}  // namespace

RealtimeReport make_thread_realtime(int fifo_priority) {
  RealtimeReport r;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    r.memory_locked = true;
  } else {
    r.warnings.push_back(std::string("mlockall failed (") + std::strerror(errno) +
                         "): page faults may delay cycles");
  }
  prefault_stack();
  sched_param sp{};
  sp.sched_priority = fifo_priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  if (rc == 0) {
    r.fifo = true;
    r.priority = fifo_priority;
  } else {
    r.warnings.push_back(std::string("SCHED_FIFO priority ") + std::to_string(fifo_priority) +
                         " not permitted (" + std::strerror(rc) +
                         "): running with normal scheduling; grant CAP_SYS_NICE or rtprio for real use");
  }
  return r;
}

}  // namespace lindelta::rt
