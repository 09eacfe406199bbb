// A lindelta_ctrl (or any program) run as a hostile user runs it: stdout and
// stderr captured apart, the exit status (-N if signal N ended it), and a
// deadline after which it counts as hung and is killed. Optionally with
// signals blocked at exec (they stay pending until the program unblocks
// them), or as another user.
#pragma once
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace lindelta::test {

struct CliResult {
  int status = 0;        // exit status, or -signal
  bool hung = false;     // killed at the deadline
  std::string out, err;  // stdout, stderr
  double seconds = 0;
  int err_lines() const {
    int n = 0;
    for (char c : err) n += c == '\n';
    return n;
  }
};

struct CliOptions {
  double deadline_s = 60;
  std::vector<int> blocked;  // signals blocked in the child from its first instruction
  int signal_at_once = 0;    // sent right after the spawn (with `blocked`, it waits pending)
};

inline CliOptions within(double deadline_s) {
  CliOptions o;
  o.deadline_s = deadline_s;
  return o;
}
// `sig` sent at once while `blocked` (which holds it) is the child's mask at exec.
inline CliOptions pending(std::vector<int> blocked, int sig) {
  CliOptions o;
  o.blocked = std::move(blocked);
  o.signal_at_once = sig;
  return o;
}

inline std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Starts `args`; wait() collects it.
class Cli {
 public:
  explicit Cli(const std::vector<std::string>& args, const CliOptions& o = {}) : opt_(o) {
    static int serial = 0;
    const std::string base = (std::filesystem::temp_directory_path() /
                              ("lindelta_cli_" + std::to_string(::getpid()) + "_" + std::to_string(serial++))).string();
    out_ = base + ".out", err_ = base + ".err";
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawnattr_t at;
    posix_spawnattr_init(&at);
    sigset_t mask;
    sigemptyset(&mask);
    for (int s : o.blocked) sigaddset(&mask, s);
    posix_spawnattr_setsigmask(&at, &mask);
    posix_spawnattr_setflags(&at, POSIX_SPAWN_SETSIGMASK);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    start_ = std::chrono::steady_clock::now();
    if (posix_spawn(&pid_, argv[0], &fa, &at, argv.data(), environ) != 0) throw std::runtime_error("spawn " + args[0]);
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&at);
    if (o.signal_at_once) ::kill(pid_, o.signal_at_once);
  }
  ~Cli() {
    if (!reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    std::remove(out_.c_str());
    std::remove(err_.c_str());
  }
  Cli(const Cli&) = delete;
  Cli& operator=(const Cli&) = delete;

  pid_t pid() const { return pid_; }
  void signal(int s) const { ::kill(pid_, s); }
  std::string out_so_far() const { return read_all(out_); }
  // Polls stdout until it holds `text` (true) or the process ended / `timeout_s` passed (false).
  bool wait_for_output(const std::string& text, double timeout_s = 60) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      if (out_so_far().find(text) != std::string::npos) return true;
      int st = 0;
      if (!reaped_ && ::waitpid(pid_, &st, WNOHANG) == pid_) {
        reaped_ = true;
        status_ = WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
        return out_so_far().find(text) != std::string::npos;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }
  CliResult wait() {
    CliResult r;
    const auto end = start_ + std::chrono::duration<double>(opt_.deadline_s);
    while (!reaped_) {
      int st = 0;
      const pid_t w = ::waitpid(pid_, &st, WNOHANG);
      if (w == pid_) {
        reaped_ = true;
        status_ = WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
        break;
      }
      if (std::chrono::steady_clock::now() > end) {
        r.hung = true;
        ::kill(pid_, SIGKILL);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    r.status = status_;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    r.out = read_all(out_);
    r.err = read_all(err_);
    return r;
  }

 private:
  CliOptions opt_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  int status_ = 0;
  std::string out_, err_;
  std::chrono::steady_clock::time_point start_;
};

inline CliResult run_cli(const std::vector<std::string>& args, const CliOptions& o = {}) { return Cli(args, o).wait(); }

// A fresh folder for one test, removed unless the test failed (to look at).
struct TestDir {
  std::filesystem::path path;
  explicit TestDir(const std::string& tag) {
    path = std::filesystem::temp_directory_path() / ("lindelta_hostile_" + tag + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TestDir() {
    if (!::testing::Test::HasFailure()) std::filesystem::remove_all(path);
  }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
  // The names in the folder, sorted, joined by spaces ("" if empty).
  std::string listing(const std::string& sub = "") const {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(path / sub, ec)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "" : " ") + n;
    return s;
  }
};

inline std::string make_fifo(const std::string& path) {
  if (::mkfifo(path.c_str(), 0644) != 0) throw std::runtime_error("mkfifo " + path);
  return path;
}

// The shipped config with the first `from` after `anchor` replaced, written
// to `dir`/name next to a copy of the URDF (whose path it names).
inline std::string edited_config(const TestDir& dir, const std::string& name,
                                 const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string y = read_all(std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml");
  for (const auto& [from, to] : edits) {
    const std::size_t at = y.find(from);
    if (at == std::string::npos) throw std::runtime_error("not in the config: " + from);
    y.replace(at, from.size(), to);
  }
  if (!std::filesystem::exists(dir / "lindelta.urdf"))
    std::filesystem::copy_file(std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.urdf", dir / "lindelta.urdf");
  std::ofstream(dir / name) << y;
  return dir / name;
}

}  // namespace lindelta::test
