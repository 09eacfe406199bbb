#include "lindelta/io/file_kind.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace lindelta::io {

FileKind file_kind_of_mode(unsigned mode) noexcept {
  switch (mode & S_IFMT) {
    case S_IFREG: return FileKind::Regular;
    case S_IFDIR: return FileKind::Directory;
    case S_IFIFO: return FileKind::Fifo;
    case S_IFSOCK: return FileKind::Socket;
    case S_IFCHR: return FileKind::CharDevice;
    case S_IFBLK: return FileKind::BlockDevice;
    default: return FileKind::Other;
  }
}

FileKind file_kind(const std::string& path) noexcept {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return FileKind::Missing;
  return file_kind_of_mode(st.st_mode);
}

const char* describe(FileKind kind) noexcept {
  switch (kind) {
    case FileKind::Missing: return "missing";
    case FileKind::Regular: return "a regular file";
    case FileKind::Directory: return "a directory";
    case FileKind::Fifo: return "a FIFO (named pipe)";
    case FileKind::Socket: return "a socket";
    case FileKind::CharDevice: return "a character device";
    case FileKind::BlockDevice: return "a block device";
    case FileKind::Other: return "not a regular file";
  }
  return "?";
}

namespace {

std::string refused(FileKind k, bool writing) {
  std::string s = std::string("is ") + describe(k) + ", not a regular file";
  if (k == FileKind::Fifo || k == FileKind::Socket)
    s += writing ? " (writing to it could wait forever for a reader)" : " (reading it could wait forever)";
  else if (k == FileKind::CharDevice)
    s += " (reading it may never end)";
  return s;
}

bool may_read(FileKind k) { return k == FileKind::Regular; }
bool may_write(FileKind k) { return k == FileKind::Regular || k == FileKind::CharDevice || k == FileKind::Missing; }

// Opens without waiting (a FIFO without a reader fails at once with ENXIO
// instead of blocking), checks what was opened, then clears O_NONBLOCK.
int open_checked(const std::string& path, int flags, bool writing, std::string& why) {
  const int fd = ::open(path.c_str(), flags | O_NONBLOCK | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int e = errno;
    why = e == ENXIO ? refused(FileKind::Fifo, writing) : std::strerror(e);
    errno = e == ENXIO ? EINVAL : e;
    return -1;
  }
  struct stat st {};
  const FileKind k = ::fstat(fd, &st) == 0 ? file_kind_of_mode(st.st_mode) : FileKind::Other;
  if (writing ? !may_write(k) : !may_read(k)) {
    ::close(fd);
    why = refused(k, writing);
    errno = k == FileKind::Directory ? EISDIR : EINVAL;
    return -1;
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  return fd;
}

}  // namespace

std::string read_problem(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::strerror(errno);
  const FileKind k = file_kind_of_mode(st.st_mode);
  return may_read(k) ? std::string() : refused(k, false);
}

std::string write_problem(const std::string& path) {
  const FileKind k = file_kind(path);
  return may_write(k) ? std::string() : refused(k, true);
}

int open_for_reading(const std::string& path, std::string& why) {
  return open_checked(path, O_RDONLY, false, why);
}

int open_for_writing(const std::string& path, std::string& why) {
  return open_checked(path, O_WRONLY | O_CREAT | O_TRUNC, true, why);
}

}  // namespace lindelta::io
