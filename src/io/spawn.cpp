#include "lindelta/io/spawn.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <signal.h>
#include <time.h>

#include <cerrno>

extern char** environ;

namespace lindelta::io {

namespace {

// waitpid, or with `cancel` a poll every 10 ms that ends the child once it is set.
int wait_for(pid_t pid, int& status, const std::atomic<bool>* cancel, bool& cancelled) {
  if (!cancel) {
    while (::waitpid(pid, &status, 0) < 0)
      if (errno != EINTR) return -1;
    return 0;
  }
  int waited_ms = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) return 0;
    if (r < 0 && errno != EINTR) return -1;
    if (cancel->load() && !cancelled) {
      cancelled = true;
      ::kill(pid, SIGTERM);
    }
    if (cancelled && (waited_ms += 10) > 2000) ::kill(pid, SIGKILL);
    const timespec ten_ms{0, 10'000'000};
    ::nanosleep(&ten_ms, nullptr);
  }
}

}  // namespace

ProgramResult run_program(const std::vector<std::string>& argv, const std::atomic<bool>* cancel) {
  ProgramResult r;
  if (argv.empty()) {
    r.error_number = EINVAL;
    return r;
  }
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ);
  if (rc != 0) {
    r.error_number = rc;
    return r;
  }
  int status = 0;
  if (wait_for(pid, status, cancel, r.cancelled) != 0) {
    r.error_number = errno;
    return r;
  }
  // glibc's posix_spawnp reports a missing program as exit 127 of the child.
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
    r.error_number = ENOENT;
    r.exit_code = 127;
    return r;
  }
  r.started = true;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  return r;
}

}  // namespace lindelta::io
