#include "lindelta/io/line_writer.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "lindelta/io/file_kind.hpp"
#include "lindelta/io/write_error.hpp"

namespace lindelta::io {

std::string write_error_text(const std::string& path, int error_number) {
  return path + ": " + std::strerror(error_number);
}

WriteError::WriteError(const std::string& path, int error_number)
    : WriteError(path, error_number, std::strerror(error_number)) {}

WriteError::WriteError(const std::string& path, int error_number, const std::string& reason)
    : Error(ErrorKind::Write, path + ": " + reason), path_(path), errno_(error_number), reason_(reason) {}

LineWriter::LineWriter(std::string path, std::size_t buffer_bytes) : path_(std::move(path)), cap_(buffer_bytes) {
  std::string why;
  fd_ = open_for_writing(path_, why);
  if (fd_ < 0) throw WriteError(path_, errno, why);
  buf_.reserve(cap_ + 4096);
}

LineWriter::~LineWriter() { close(); }

bool LineWriter::append(std::string_view lines) noexcept {
  if (failed() || fd_ < 0) return false;
  if (buf_.size() + lines.size() > cap_ && !write_out()) return false;
  if (lines.size() > cap_) {  // a block larger than the buffer: straight through
    buf_.assign(lines.data(), lines.size());  // may allocate once; set-up sized buffers avoid it
    return write_out();
  }
  buf_.append(lines.data(), lines.size());
  return true;
}

bool LineWriter::write_out() noexcept {
  std::size_t done = 0;
  while (done < buf_.size()) {
    const ssize_t n = ::write(fd_, buf_.data() + done, buf_.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      errno_ = n < 0 ? errno : ENOSPC;  // write(2) returning 0 for a regular file means no room
      break;
    }
  }
  if (failed()) {
    // Keep whole lines only: cut the file back to the last '\n' that reached it.
    std::size_t whole = done;
    while (whole > 0 && buf_[whole - 1] != '\n') --whole;
    if (whole < done) {
      if (::ftruncate(fd_, static_cast<off_t>(offset_ + whole)) != 0) {
        // /dev/full and pipes cannot be cut; nothing more to do there.
      }
    }
    offset_ += whole;
  } else {
    offset_ += done;
  }
  buf_.clear();
  return !failed();
}

bool LineWriter::flush() noexcept {
  if (failed() || fd_ < 0) return !failed();
  return buf_.empty() || write_out();
}

bool LineWriter::close() noexcept {
  if (fd_ < 0) return !failed();
  flush();
  if (::close(fd_) != 0 && !failed()) errno_ = errno;  // e.g. NFS reports ENOSPC only here
  fd_ = -1;
  return !failed();
}

std::string LineWriter::error_text() const { return write_error_text(path_, errno_); }

void LineWriter::throw_error() const { throw WriteError(path_, errno_); }

void write_file(const std::string& path, std::string_view text) {
  if (const std::string why = write_problem(path); !why.empty()) throw WriteError(path, EINVAL, why);
  if (file_kind(path) == FileKind::CharDevice) {  // /dev/null, /dev/full: no rename there
    LineWriter w(path, text.size() + 1);
    if (!(w.append(text) && w.close())) w.throw_error();
    return;
  }
  const std::string tmp = path + ".tmp";
  bool ok = false;
  int err = 0;
  try {
    LineWriter w(tmp, text.size() + 1);
    ok = w.append(text) && w.close();
    err = w.error_number();
  } catch (const WriteError& e) {
    throw WriteError(path, e.error_number(), e.reason());
  }
  if (ok && std::rename(tmp.c_str(), path.c_str()) != 0) {
    ok = false;
    err = errno;
  }
  if (!ok) {
    std::remove(tmp.c_str());
    throw WriteError(path, err);
  }
}

}  // namespace lindelta::io
