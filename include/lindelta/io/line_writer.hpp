// A text file written as whole lines, with every write checked. Lines are
// buffered and handed to write(2) in blocks; when the disk fills (or any
// write fails) the file is cut back to its last whole line, the writer stops
// writing and remembers the errno, so a reader of the file never sees half a
// row and the caller learns which file and why. Nothing here throws after the
// file is open, and nothing aborts (unlike an ostream whose destructor meets
// a full disk).
#pragma once
#include <cstdint>
#include <string>
#include <string_view>

namespace lindelta::io {

class LineWriter {
 public:
  // Creates or truncates `path`; throws WriteError if it cannot be opened.
  explicit LineWriter(std::string path, std::size_t buffer_bytes = 1 << 16);
  ~LineWriter();  // closes; an error not yet asked for is lost: call close()
  LineWriter(const LineWriter&) = delete;
  LineWriter& operator=(const LineWriter&) = delete;

  // Appends `lines` (ending in '\n'); writes out the buffer when it is full.
  // False once a write has failed (the text is then dropped).
  bool append(std::string_view lines) noexcept;
  bool flush() noexcept;  // writes what is buffered; false once failed
  bool close() noexcept;  // flush + close(2); false if anything failed; idempotent

  bool failed() const noexcept { return errno_ != 0; }
  int error_number() const noexcept { return errno_; }
  std::string error_text() const;  // "PATH: No space left on device"
  [[noreturn]] void throw_error() const;
  void throw_if_failed() const {
    if (failed()) throw_error();
  }
  const std::string& path() const noexcept { return path_; }
  std::uint64_t bytes() const noexcept { return offset_; }  // whole lines on disk

 private:
  bool write_out() noexcept;
  std::string path_;
  std::string buf_;
  std::size_t cap_;
  int fd_ = -1;
  int errno_ = 0;
  std::uint64_t offset_ = 0;
};

// Writes `text` to `path` whole or not at all: into PATH.tmp, then renamed
// over PATH. Throws WriteError naming PATH (the temporary file is removed).
void write_file(const std::string& path, std::string_view text);

}  // namespace lindelta::io
