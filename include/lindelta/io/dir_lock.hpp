// One process at a time in a folder: an exclusive flock(2) on the folder
// itself (no lock file is left behind), held as long as the DirLock lives
// and released by the kernel when the process ends however it ends. A
// second process is refused at once and told who holds it (the pid, from
// /proc/locks), never made to wait.
#pragma once
#include <sys/types.h>

#include <optional>
#include <stdexcept>
#include <string>

#include "lindelta/error.hpp"

namespace lindelta::io {

// The folder is locked by another process (`holder`, when /proc/locks names it).
class DirInUse : public Error {
 public:
  DirInUse(const std::string& dir, std::optional<pid_t> holder);
  const std::string& dir() const noexcept { return dir_; }
  std::optional<pid_t> holder() const noexcept { return holder_; }

 private:
  std::string dir_;
  std::optional<pid_t> holder_;
};

class DirLock {
 public:
  DirLock() = default;  // holds nothing
  // Locks the existing folder `dir`. Throws DirInUse if another open file
  // description holds it, WriteError (naming `dir`) if it cannot be opened. A
  // file system without flock (some network mounts) gives an unlocked DirLock
  // with warning() saying so, rather than refusing every run there.
  explicit DirLock(const std::string& dir);
  ~DirLock();
  DirLock(DirLock&& o) noexcept;
  DirLock& operator=(DirLock&& o) noexcept;
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

  bool locked() const noexcept { return fd_ >= 0; }
  const std::string& warning() const noexcept { return warning_; }
  void release() noexcept;

 private:
  int fd_ = -1;
  std::string warning_;
};

// The pid holding a FLOCK lock on the file (device, inode), from /proc/locks.
std::optional<pid_t> flock_holder(dev_t device, ino_t inode);

}  // namespace lindelta::io
