// What a path names and whether lindelta may read or write it: a FIFO is
// refused at once, reader or not (open never waits on it), a folder or a
// device is not a file to read, /dev/null and /dev/full are files to write.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "lindelta/io/file_kind.hpp"
#include "lindelta/io/line_writer.hpp"
#include "lindelta/io/write_error.hpp"

using namespace lindelta::io;
namespace fs = std::filesystem;

namespace {

struct Dir {
  fs::path p = fs::temp_directory_path() / ("lindelta_kind_" + std::to_string(::getpid()) + "_" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
  Dir() { fs::create_directories(p); }
  ~Dir() { fs::remove_all(p); }
  std::string operator/(const char* n) const { return (p / n).string(); }
};

TEST(FileKind, NamesWhatIsThere) {
  Dir d;
  std::ofstream(d / "f") << "x";
  ASSERT_EQ(::mkfifo((d / "fifo").c_str(), 0644), 0);
  EXPECT_EQ(file_kind(d / "f"), FileKind::Regular);
  EXPECT_EQ(file_kind(d.p.string()), FileKind::Directory);
  EXPECT_EQ(file_kind(d / "fifo"), FileKind::Fifo);
  EXPECT_EQ(file_kind("/dev/null"), FileKind::CharDevice);
  EXPECT_EQ(file_kind(d / "none"), FileKind::Missing);
  EXPECT_STREQ(describe(FileKind::Fifo), "a FIFO (named pipe)");
}

TEST(FileKind, OnlyRegularFilesAreRead) {
  Dir d;
  std::ofstream(d / "f") << "x";
  ASSERT_EQ(::mkfifo((d / "fifo").c_str(), 0644), 0);
  EXPECT_EQ(read_problem(d / "f"), "");
  EXPECT_EQ(read_problem(d.p.string()), "is a directory, not a regular file");
  EXPECT_EQ(read_problem(d / "fifo"), "is a FIFO (named pipe), not a regular file (reading it could wait forever)");
  EXPECT_EQ(read_problem("/dev/zero"), "is a character device, not a regular file (reading it may never end)");
  EXPECT_EQ(read_problem(d / "none"), "No such file or directory");
  std::string why;
  EXPECT_LT(open_for_reading(d / "fifo", why), 0);  // returns at once: no writer needed
  EXPECT_EQ(errno, EINVAL);
  const int fd = open_for_reading(d / "f", why);
  EXPECT_GE(fd, 0) << why;
  ::close(fd);
}

TEST(FileKind, FifosAreNeverWrittenWithOrWithoutAReader) {
  Dir d;
  ASSERT_EQ(::mkfifo((d / "fifo").c_str(), 0644), 0);
  EXPECT_EQ(write_problem(d / "fifo"), "is a FIFO (named pipe), not a regular file (writing to it could wait forever for a reader)");
  std::string why;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_LT(open_for_writing(d / "fifo", why), 0);  // no reader: a plain open(2) would block here for ever
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  EXPECT_EQ(why, write_problem(d / "fifo"));
  const int reader = ::open((d / "fifo").c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  EXPECT_LT(open_for_writing(d / "fifo", why), 0);  // with a reader: opened, seen to be a FIFO, closed
  EXPECT_EQ(why, write_problem(d / "fifo"));
  ::close(reader);
  try {
    LineWriter w(d / "fifo");
    FAIL() << "a LineWriter opened a FIFO";
  } catch (const WriteError& e) {
    EXPECT_EQ(std::string(e.what()), (d / "fifo") + ": " + write_problem(d / "fifo"));
  }
  EXPECT_THROW(write_file(d / "fifo", "x\n"), WriteError);
  EXPECT_FALSE(fs::exists(d / "fifo.tmp"));
}

TEST(FileKind, NewRegularAndCharacterDevicesAreWritten) {
  Dir d;
  EXPECT_EQ(write_problem(d / "new"), "");
  EXPECT_EQ(write_problem("/dev/null"), "");
  EXPECT_EQ(write_problem(d.p.string()), "is a directory, not a regular file");
  std::string why;
  const int fd = open_for_writing("/dev/null", why);
  EXPECT_GE(fd, 0) << why;
  ::close(fd);
  EXPECT_NO_THROW(write_file("/dev/null", "x\n"));
  EXPECT_NO_THROW(write_file(d / "new", "x\n"));
  EXPECT_EQ(fs::file_size(d / "new"), 2u);
}

}  // namespace
