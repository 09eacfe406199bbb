// What a path names, and whether lindelta may read or write it as a file.
// Every file lindelta reads must be a regular file: a FIFO, a socket or a
// device (/dev/zero) would make a read wait forever or never end, and a
// directory is not a file. Every file it writes must be new, a regular file,
// or a character device such as /dev/null or /dev/full (which never make a
// writer wait); a FIFO nobody reads would block the writer at open or at the
// first full pipe, so it is refused. The open_* functions check the file they
// opened (fstat of the descriptor, not only of the path), and open without
// waiting on a FIFO, so a path swapped for a FIFO after the check is caught too.
#pragma once
#include <string>

namespace lindelta::io {

enum class FileKind { Missing, Regular, Directory, Fifo, Socket, CharDevice, BlockDevice, Other };

// Follows symlinks; Missing when nothing is there (or the path cannot be looked up).
FileKind file_kind(const std::string& path) noexcept;
FileKind file_kind_of_mode(unsigned mode) noexcept;  // st_mode's type bits
// "a directory", "a FIFO (named pipe)", "a character device", ...
const char* describe(FileKind kind) noexcept;

// "" if `path` can be read as a file, else why not, in words that end a
// sentence starting with the path: "is a FIFO (named pipe), not a regular file".
std::string read_problem(const std::string& path);
// "" if `path` may be written (new, regular, or a character device), else why not.
std::string write_problem(const std::string& path);

// open(2) of a file lindelta reads (O_RDONLY) or writes (O_WRONLY|O_CREAT|O_TRUNC,
// 0644): the descriptor, or -1 with `why` set ("No such file or directory", "is a
// FIFO (named pipe), not a regular file") and errno set (EINVAL for a refused kind).
int open_for_reading(const std::string& path, std::string& why);
int open_for_writing(const std::string& path, std::string& why);

}  // namespace lindelta::io
