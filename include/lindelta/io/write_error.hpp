// What every file lindelta writes fails with: the file and the system's words
// for why ("out/run.csv: No space left on device"). main() turns it into one
// line on stderr and exit status 8.
#pragma once
#include <stdexcept>
#include <string>

#include "lindelta/error.hpp"

namespace lindelta::io {

class WriteError : public Error {
 public:
  WriteError(const std::string& path, int error_number);
  // With the reason in words instead of strerror's ("is a FIFO (named pipe), not a regular file").
  WriteError(const std::string& path, int error_number, const std::string& reason);
  const std::string& path() const noexcept { return path_; }
  int error_number() const noexcept { return errno_; }
  const std::string& reason() const noexcept { return reason_; }  // what follows "PATH: "

 private:
  std::string path_;
  int errno_;
  std::string reason_;
};

// "PATH: <strerror(errno)>", the text of a WriteError.
std::string write_error_text(const std::string& path, int error_number);

}  // namespace lindelta::io
