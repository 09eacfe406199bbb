#include "lindelta/run/bus_log_file.hpp"

#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <vector>

#include "lindelta/io/file_kind.hpp"
#include "lindelta/io/write_error.hpp"

namespace lindelta::run {

namespace {
// How often the writer empties the ring (140 frames at 1 kHz), into a stdio
// buffer large enough that the file sees a write only every few hundred ms:
// writes are cheap in the cycle's terms, not on a network or a guest's 9p folder.
constexpr auto kWriteInterval = std::chrono::milliseconds(20);
constexpr std::size_t kFileBuffer = 1u << 16;

std::int64_t now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
}  // namespace

struct BusLogFile::Shared {
  Shared(can::Bus& inner, std::size_t capacity, bool wall_clock, const char* iface) : log(inner, capacity, wall_clock, iface) {}
  can::LoggedBus log;
  std::vector<char> buffer;  // the file's stdio buffer
  std::FILE* file = nullptr;
  std::string path;
  std::atomic<std::uint64_t> written{0};
  std::atomic<bool> failed{false}, stop{false};
  std::atomic<std::int64_t> busy_since{0};  // CLOCK_MONOTONIC ns when the writer entered a write; 0: not writing
  std::mutex m;
  std::condition_variable cv;
  bool done = false;  // the writer closed the file (under m)
  std::string error;  // under m

  void fail(const std::string& text) {
    std::lock_guard<std::mutex> g(m);
    if (error.empty()) error = text;
    failed.store(true, std::memory_order_release);
  }
  // After a write error the ring is still emptied (so nobody waits for it), into nothing.
  void drain() {
    std::FILE* out = failed.load(std::memory_order_acquire) ? nullptr : file;
    errno = 0;
    busy_since.store(now_ns(), std::memory_order_release);
    const std::size_t n = log.flush(out, false);
    busy_since.store(0, std::memory_order_release);
    if (!out) return;
    if (std::ferror(out)) return fail(io::write_error_text(path, errno ? errno : EIO));
    written.fetch_add(n, std::memory_order_relaxed);
  }
  void run() {
    while (!stop.load(std::memory_order_acquire)) {
      drain();
      std::this_thread::sleep_for(kWriteInterval);
    }
    drain();
    busy_since.store(now_ns(), std::memory_order_release);
    const int closed = std::fclose(file);
    const int e = errno;
    busy_since.store(0, std::memory_order_release);
    if (closed != 0 && !failed.load()) fail(io::write_error_text(path, e));
    std::lock_guard<std::mutex> g(m);
    done = true;
    cv.notify_all();
  }
};

BusLogFile::BusLogFile(can::Bus& inner, const std::string& path, const char* iface, bool wall_clock, std::size_t capacity)
    : BusLogFile(inner, [&] {
        std::string why;
        const int fd = io::open_for_writing(path, why);
        if (fd < 0) throw io::WriteError(path, errno, why);
        return fd;
      }(), path, iface, wall_clock, capacity) {}

BusLogFile::BusLogFile(can::Bus& inner, int fd, const std::string& name, const char* iface, bool wall_clock,
                       std::size_t capacity)
    : sh_(std::make_shared<Shared>(inner, capacity, wall_clock, iface)), path_(name) {
  sh_->path = name;
  sh_->file = ::fdopen(fd, "w");
  if (!sh_->file) {
    const int e = errno;
    ::close(fd);
    throw io::WriteError(name, e);
  }
  sh_->buffer.resize(kFileBuffer);
  std::setvbuf(sh_->file, sh_->buffer.data(), _IOFBF, sh_->buffer.size());
  thread_ = std::thread([s = sh_] { s->run(); });
}

BusLogFile::~BusLogFile() { finish(); }

can::Bus& BusLogFile::bus() noexcept { return sh_->log; }
std::size_t BusLogFile::capacity() const noexcept { return sh_->log.capacity(); }
std::uint64_t BusLogFile::frames_written() const noexcept { return sh_->written.load(std::memory_order_relaxed); }
std::size_t BusLogFile::dropped() const noexcept { return sh_->log.dropped(); }
bool BusLogFile::failed() const noexcept { return sh_->failed.load(std::memory_order_acquire); }

std::string BusLogFile::error() const {
  std::lock_guard<std::mutex> g(sh_->m);
  return sh_->error;
}

bool BusLogFile::stalled() const noexcept {
  const std::int64_t since = sh_->busy_since.load(std::memory_order_acquire);
  return since != 0 && now_ns() - since > std::chrono::nanoseconds(kStall).count();
}

std::size_t BusLogFile::backlog() const noexcept { return stalled() ? 0 : sh_->log.queued(); }

void BusLogFile::finish() noexcept {
  if (finished_) return;
  finished_ = true;
  sh_->log.enable(false);
  sh_->stop.store(true, std::memory_order_release);
  bool done = false;
  {
    std::unique_lock<std::mutex> g(sh_->m);
    done = sh_->cv.wait_for(g, kFinishDeadline, [this] { return sh_->done; });
  }
  if (done) {
    thread_.join();
    return;
  }
  // The writer is stuck in the file (a hung file system): leave it to end on its
  // own with the state it shares, and say the log is incomplete.
  thread_.detach();
  try {
    sh_->fail(path_ + ": took no data for " + std::to_string(kFinishDeadline.count() / 1000) +
              " s (a file system that hangs?): the log is incomplete");
  } catch (...) {
  }
}

}  // namespace lindelta::run
