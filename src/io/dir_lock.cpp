#include "lindelta/io/dir_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "lindelta/io/write_error.hpp"

namespace lindelta::io {

namespace {
std::string in_use_text(const std::string& dir, std::optional<pid_t> holder) {
  return dir + ": in use by another process" + (holder ? " (pid " + std::to_string(*holder) + ")" : std::string());
}
}  // namespace

DirInUse::DirInUse(const std::string& dir, std::optional<pid_t> holder)
    : Error(ErrorKind::Usage, in_use_text(dir, holder)), dir_(dir), holder_(holder) {}

// /proc/locks lines: "1: FLOCK  ADVISORY  WRITE 1234 08:01:5678 0 EOF" (pid,
// major:minor:inode); a waiter's line has "->" after the number.
std::optional<pid_t> flock_holder(dev_t device, ino_t inode) {
  std::ifstream in("/proc/locks");
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string id, type, mode, access, where;
    long pid = 0;
    if (!(words >> id >> type)) continue;
    if (type == "->") continue;
    if (!(words >> mode >> access >> pid >> where) || type != "FLOCK") continue;
    unsigned maj = 0, min = 0;
    unsigned long long ino = 0;
    if (std::sscanf(where.c_str(), "%x:%x:%llu", &maj, &min, &ino) != 3) continue;
    if (makedev(maj, min) == device && ino == inode && pid > 0) return static_cast<pid_t>(pid);
  }
  return std::nullopt;
}

DirLock::DirLock(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw WriteError(dir, errno);
  if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
    fd_ = fd;
    return;
  }
  const int e = errno;
  if (e == EWOULDBLOCK) {
    struct stat st {};
    std::optional<pid_t> holder;
    if (::fstat(fd, &st) == 0) holder = flock_holder(st.st_dev, st.st_ino);
    ::close(fd);
    throw DirInUse(dir, holder);
  }
  ::close(fd);
  warning_ = dir + ": cannot be locked (" + std::strerror(e) + "): a second run into it would not be refused";
}

DirLock::~DirLock() { release(); }

void DirLock::release() noexcept {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor of the description drops the lock
  fd_ = -1;
}

DirLock::DirLock(DirLock&& o) noexcept : fd_(o.fd_), warning_(std::move(o.warning_)) { o.fd_ = -1; }

DirLock& DirLock::operator=(DirLock&& o) noexcept {
  if (this != &o) {
    release();
    fd_ = o.fd_;
    warning_ = std::move(o.warning_);
    o.fd_ = -1;
  }
  return *this;
}

}  // namespace lindelta::io
