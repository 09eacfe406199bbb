// `lindelta_ctrl` as a child process with its stdout on a pipe: read its
// progress lines as they come, send it real signals, collect its exit status.
#pragma once
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace lindelta::test {

class CtrlProcess {
 public:
  explicit CtrlProcess(const std::vector<std::string>& args) {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
    posix_spawn_file_actions_addclose(&fa, fds[0]);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), environ) != 0) throw std::runtime_error("spawn " + args[0]);
    posix_spawn_file_actions_destroy(&fa);
    close(fds[1]);
    fd_ = fds[0];
    start_ = std::chrono::steady_clock::now();
  }
  ~CtrlProcess() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (fd_ >= 0) close(fd_);
  }

  // Reads lines until one contains `text` (true) or the timeout / end of output (false).
  bool wait_for(const std::string& text, double timeout_s = 60) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      for (; scanned_ < lines_.size(); ++scanned_)
        if (lines_[scanned_].find(text) != std::string::npos) {
          ++scanned_;
          return true;
        }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0 || !read_some(static_cast<int>(left.count()))) return false;
    }
  }
  void signal(int s) { kill(pid_, s); }
  // The terminal goes away: nobody reads stdout any more.
  void close_output() {
    close(fd_);
    fd_ = -1;
  }
  // Exit status (-signal if killed by one); reads the rest of the output.
  int wait() {
    while (fd_ >= 0 && read_some(1000)) {
    }
    int st = 0;
    waitpid(pid_, &st, 0);
    reaped_ = true;
    end_ = std::chrono::steady_clock::now();
    return WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
  }
  std::string output() const {
    std::string s;
    for (const auto& l : lines_) s += l + "\n";
    return s;
  }
  double seconds() const { return std::chrono::duration<double>(end_ - start_).count(); }
  double since(std::chrono::steady_clock::time_point t) const { return std::chrono::duration<double>(end_ - t).count(); }

 private:
  bool read_some(int timeout_ms) {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, timeout_ms) <= 0) return false;
    char buf[4096];
    const ssize_t n = read(fd_, buf, sizeof buf);
    if (n <= 0) return false;
    for (ssize_t i = 0; i < n; ++i) {
      if (buf[i] == '\n') {
        lines_.push_back(partial_);
        partial_.clear();
      } else {
        partial_ += buf[i];
      }
    }
    return true;
  }
  pid_t pid_ = -1;
  int fd_ = -1;
  bool reaped_ = false;
  std::vector<std::string> lines_;
  std::size_t scanned_ = 0;
  std::string partial_;
  std::chrono::steady_clock::time_point start_, end_;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace lindelta::test
