// Writing on a full disk: a real 64 KiB tmpfs and /dev/full. The writer
// reports the file and errno text, never throws after opening, never aborts,
// and leaves only whole lines behind.
#include <gtest/gtest.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../support/tiny_fs.hpp"
#include "lindelta/io/line_writer.hpp"
#include "lindelta/io/write_error.hpp"

using lindelta::io::LineWriter;
using lindelta::io::WriteError;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string line(int k) { return "row " + std::to_string(k) + ",0.123456789,0.987654321,-0.5\n"; }

TEST(LineWriter, DevFullFailsWithTheFileAndErrnoText) {
  LineWriter w("/dev/full", 256);
  for (int k = 0; k < 100 && w.append(line(k)); ++k) {
  }
  EXPECT_FALSE(w.close());
  EXPECT_EQ(w.error_number(), ENOSPC);
  EXPECT_EQ(w.error_text(), "/dev/full: No space left on device");
  EXPECT_THROW(w.throw_if_failed(), WriteError);
}

TEST(LineWriter, FullTinyFilesystemKeepsWholeLinesOnly) {
  LINDELTA_TINY_FS(fs, "lines");
  const std::string file = fs.file("run.csv");
  std::string written;
  bool failed = false;
  {
    LineWriter w(file, 1000);  // blocks that do not end on a line boundary of the disk
    for (int k = 0; k < 100000; ++k) {
      if (!w.append(line(k))) {
        failed = true;
        break;
      }
      written += line(k);
    }
    EXPECT_FALSE(w.close());
    EXPECT_EQ(w.error_number(), ENOSPC) << w.error_text();
    EXPECT_EQ(w.error_text(), file + ": No space left on device");
    EXPECT_EQ(std::filesystem::file_size(file), w.bytes());
  }
  ASSERT_TRUE(failed) << "64 KiB never filled";
  const std::string on_disk = slurp(file);
  ASSERT_FALSE(on_disk.empty());
  EXPECT_EQ(on_disk.back(), '\n') << "the last row is cut";
  EXPECT_EQ(on_disk, written.substr(0, on_disk.size())) << "the file is not a prefix of what was written";
  EXPECT_GT(on_disk.size(), 32u * 1024) << "most of the 64 KiB should hold rows";
}

TEST(LineWriter, WriteFileIsWholeOrNotAtAll) {
  LINDELTA_TINY_FS(fs, "whole");
  const std::string report = fs.file("report.txt");
  lindelta::io::write_file(report, "the previous report\n");
  const std::string big(200 * 1024, 'x');
  try {
    lindelta::io::write_file(report, big);
    FAIL() << "200 KiB fit in 64 KiB";
  } catch (const WriteError& e) {
    EXPECT_EQ(e.path(), report);
    EXPECT_EQ(std::string(e.what()), report + ": No space left on device");
  }
  EXPECT_EQ(slurp(report), "the previous report\n");
  EXPECT_FALSE(std::filesystem::exists(report + ".tmp"));
}

TEST(LineWriter, UnopenableFileThrowsNamingIt) {
  try {
    LineWriter w("/nonexistent-folder/x.csv");
    FAIL();
  } catch (const WriteError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent-folder/x.csv: No such file or directory");
  }
}

}  // namespace
