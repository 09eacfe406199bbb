#include "lindelta/rt/cyclictest.hpp"

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>

extern char** environ;

namespace lindelta::rt {

namespace {

// Whitespace-separated unsigned integers of `s`; false if a word is not one.
bool parse_uints(std::string_view s, std::vector<std::uint64_t>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    if (i == s.size()) break;
    std::uint64_t v = 0;
    std::size_t digits = 0;
    for (; i < s.size() && s[i] >= '0' && s[i] <= '9'; ++i, ++digits) {
      if (v > (UINT64_MAX - 9) / 10) return false;
      v = v * 10 + static_cast<std::uint64_t>(s[i] - '0');
    }
    if (digits == 0 || (i < s.size() && s[i] != ' ' && s[i] != '\t')) return false;
    out.push_back(v);
  }
  return true;
}

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

// After SIGTERM it gets one second to end, then SIGKILL (finish's timeout path).
template <typename TimePoint>
void deadline_after_cancel(TimePoint& deadline) {
  deadline = std::min<TimePoint>(deadline, std::chrono::steady_clock::now() + std::chrono::seconds(1));
}

}  // namespace

std::optional<LatencySummary> parse_cyclictest_histogram(std::string_view text, std::string& why) {
  std::vector<std::uint64_t> bins, words;
  std::uint64_t beyond = 0, rows = 0;
  std::optional<std::uint64_t> max_us;
  bool total = false;
  std::size_t a = 0;
  while (a <= text.size()) {
    std::size_t b = text.find('\n', a);
    if (b == std::string_view::npos) b = text.size();
    std::string_view line = text.substr(a, b - a);
    a = b + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (starts_with(line, "#")) {
      const std::size_t colon = line.find(':');
      const std::string_view values = colon == std::string_view::npos ? std::string_view() : line.substr(colon + 1);
      if (starts_with(line, "# Total:")) {
        total = true;
      } else if (starts_with(line, "# Max Latencies:")) {
        if (!parse_uints(values, words) || words.empty()) {
          why = "cyclictest: unreadable line '" + std::string(line) + "'";
          return std::nullopt;
        }
        max_us = *std::max_element(words.begin(), words.end());
      } else if (starts_with(line, "# Histogram Overflows:")) {
        if (!parse_uints(values, words)) {
          why = "cyclictest: unreadable line '" + std::string(line) + "'";
          return std::nullopt;
        }
        for (const std::uint64_t n : words) beyond += n;
      }
      continue;
    }
    if (total || line.empty()) continue;  // after "# Total:" come the overflows' cycle numbers
    if (!parse_uints(line, words) || words.size() < 2) continue;  // not a histogram row (a warning)
    if (words[0] > 10'000'000) {
      why = "cyclictest: histogram bin beyond 10 s";
      return std::nullopt;
    }
    const auto bin = static_cast<std::size_t>(words[0]);
    if (bins.size() <= bin) bins.resize(bin + 1, 0);
    for (std::size_t k = 1; k < words.size(); ++k) bins[bin] += words[k];
    ++rows;
  }
  if (rows == 0 || !max_us) {
    why = rows == 0 ? "cyclictest printed no histogram" : "cyclictest printed no '# Max Latencies:' line";
    return std::nullopt;
  }
  return summarize_bins(bins, beyond, static_cast<double>(*max_us));
}

std::vector<std::string> cyclictest_args(const CyclictestOptions& o) {
  std::vector<std::string> a{o.program, "-q", "-i", std::to_string(o.interval_us), "-l", std::to_string(o.loops),
                             "-h", std::to_string(o.histogram_us)};
  if (o.priority > 0) {
    a.push_back("-p");
    a.push_back(std::to_string(o.priority));
  }
  if (o.mlock) a.push_back("-m");
  return a;
}

Cyclictest::Cyclictest(const CyclictestOptions& o) : args_(cyclictest_args(o)) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error(std::string("cyclictest: pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 2);  // its messages too: the error names them
  posix_spawn_file_actions_addclose(&fa, fds[0]);
  std::vector<char*> argv;
  for (std::string& s : args_) argv.push_back(s.data());
  argv.push_back(nullptr);
  const int rc = posix_spawnp(&pid_, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    pid_ = -1;
    if (rc == ENOENT)
      throw CyclictestMissing("cyclictest not found on PATH: install rt-tests (apt-get install rt-tests)");
    throw std::runtime_error("cannot start cyclictest: " + std::string(std::strerror(rc)));
  }
  out_ = fds[0];
}

Cyclictest::~Cyclictest() {
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  if (out_ >= 0) close(out_);
}

std::string Cyclictest::command() const {
  std::string s;
  for (const std::string& a : args_) s += (s.empty() ? "" : " ") + a;
  return s;
}

std::optional<LatencySummary> Cyclictest::finish(double timeout_s, std::string& error, const std::atomic<bool>* cancel) {
  std::string text;
  auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  bool timed_out = false, cancelled = false;
  for (;;) {
    if (cancel && cancel->load() && !cancelled) {  // the operator's stop: no cyclictest left running
      cancelled = true;
      kill(pid_, SIGTERM);
      deadline_after_cancel(deadline);
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{out_, POLLIN, 0};
    const int r = poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 50)));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) continue;
    char buf[8192];
    const ssize_t n = read(out_, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  if (timed_out) kill(pid_, SIGKILL);
  int st = 0;
  while (waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  close(out_);
  out_ = -1;
  // Its own words for a failure: the last line that is not a histogram row or comment.
  std::string said;
  for (std::size_t a = 0; a < text.size();) {
    std::size_t b = text.find('\n', a);
    if (b == std::string::npos) b = text.size();
    const std::string line = text.substr(a, b - a);
    a = b + 1;
    if (!line.empty() && line[0] != '#' && !(line[0] >= '0' && line[0] <= '9')) said = line;
  }
  if (cancelled) {
    error = "cyclictest ended by the operator's stop";
    return std::nullopt;
  }
  if (timed_out) {
    error = "cyclictest did not end in time (killed)";
    return std::nullopt;
  }
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
    error = WIFEXITED(st) ? "cyclictest exited with status " + std::to_string(WEXITSTATUS(st))
                          : "cyclictest killed by signal " + std::to_string(WTERMSIG(st));
    if (!said.empty()) error += ": " + said;
    return std::nullopt;
  }
  auto s = parse_cyclictest_histogram(text, error);
  if (!s && !said.empty()) error += " (it said: " + said + ")";
  return s;
}

}  // namespace lindelta::rt
