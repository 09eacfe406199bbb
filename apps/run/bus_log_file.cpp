#include "lindelta/run/bus_log_file.hpp"

#include <cerrno>
#include <chrono>

#include "lindelta/io/write_error.hpp"

namespace lindelta::run {

namespace {
// How often the writer empties the ring (140 frames at 1 kHz), into a stdio
// buffer large enough that the file sees a write only every few hundred ms:
// writes are cheap in the cycle's terms, not on a network or a guest's 9p folder.
constexpr auto kWriteInterval = std::chrono::milliseconds(20);
constexpr std::size_t kFileBuffer = 1u << 16;
}  // namespace

BusLogFile::BusLogFile(can::Bus& inner, const std::string& path, const char* iface, bool wall_clock,
                       std::size_t capacity)
    : log_(inner, capacity, wall_clock, iface), path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw io::WriteError(path, errno);
  buffer_.resize(kFileBuffer);
  std::setvbuf(file_, buffer_.data(), _IOFBF, buffer_.size());
  thread_ = std::thread([this] {
    while (!stop_.load(std::memory_order_acquire)) {
      drain();
      std::this_thread::sleep_for(kWriteInterval);
    }
  });
}

BusLogFile::~BusLogFile() { finish(); }

// After a write error the ring is still emptied (so nobody waits for it), into nothing.
void BusLogFile::drain() noexcept {
  std::FILE* out = failed() ? nullptr : file_;
  errno = 0;
  const std::size_t n = log_.flush(out, false);
  if (!out) return;
  if (std::ferror(out)) {
    error_ = io::write_error_text(path_, errno ? errno : EIO);
    failed_.store(true, std::memory_order_release);
    return;
  }
  written_.fetch_add(n, std::memory_order_relaxed);
}

void BusLogFile::finish() noexcept {
  if (finished_) return;
  finished_ = true;
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  log_.enable(false);
  drain();
  if (file_ && std::fclose(file_) != 0 && !failed()) {
    error_ = io::write_error_text(path_, errno);
    failed_.store(true, std::memory_order_release);
  }
  file_ = nullptr;
}

}  // namespace lindelta::run
