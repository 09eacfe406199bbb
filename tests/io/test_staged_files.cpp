// Files that belong together are written whole and together or not at all:
// nothing has its name before commit(), nothing (not even a folder created
// for them) is left when commit() is never reached, and a full or read-only
// file system is known before anything is written.
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <filesystem>
#include <fstream>

#include "../support/tiny_fs.hpp"
#include "lindelta/io/staged_files.hpp"
#include "lindelta/io/write_error.hpp"

using namespace lindelta::io;
namespace fs = std::filesystem;

namespace {

TEST(StagedFiles, NothingHasItsNameBeforeCommitAndNothingIsLeftWithout) {
  LINDELTA_TINY_FS(tiny, "staged");
  {
    StagedFiles f;
    f.make_folder(tiny.file("a/b"));
    f.write(tiny.file("a/b/x.yaml"), "x: 1\n");
    f.write(tiny.file("a/b/x.urdf"), "<robot/>\n");
    EXPECT_FALSE(fs::exists(tiny.file("a/b/x.yaml")));
    EXPECT_TRUE(fs::exists(tiny.file("a/b/x.yaml.tmp")));
  }  // never committed
  EXPECT_TRUE(fs::is_empty(tiny.path())) << "the temporary files or the folders were left";
  StagedFiles f;
  f.make_folder(tiny.file("a"));
  f.write(tiny.file("a/x.yaml"), "x: 1\n");
  const std::string tmp = f.add(tiny.file("a/x.csv"));
  std::ofstream(tmp) << "t\n";
  f.commit();
  EXPECT_EQ(fs::file_size(tiny.file("a/x.yaml")), 5u);
  EXPECT_TRUE(fs::exists(tiny.file("a/x.csv")));
  EXPECT_FALSE(fs::exists(tiny.file("a/x.yaml.tmp")));
}

TEST(StagedFiles, AFullDiskNamesTheFileAndLeavesNothing) {
  LINDELTA_TINY_FS(tiny, "staged_full");
  try {
    StagedFiles f;
    f.write(tiny.file("small.yaml"), "x: 1\n");
    f.write(tiny.file("big.csv"), std::string(200000, 'x') + "\n");
    FAIL() << "200 kB fit in 64 KiB";
  } catch (const WriteError& e) {
    EXPECT_EQ(std::string(e.what()), tiny.file("big.csv") + ": No space left on device");
  }
  EXPECT_TRUE(fs::is_empty(tiny.path()));
}

TEST(StagedFiles, CheckWritableKnowsAReadOnlyOrFullFileSystemFirst) {
  LINDELTA_TINY_FS(tiny, "staged_check");
  EXPECT_NO_THROW(check_writable(tiny.file("new/folder/x.yaml")));  // the nearest folder that exists decides
  {
    std::ofstream fill(tiny.file("fill"), std::ios::binary);
    const std::string block(4096, 'x');
    for (int k = 0; k < 64 && fill.write(block.data(), block.size()); ++k) {
    }
  }
  try {
    check_writable(tiny.file("x.yaml"));
    FAIL() << "a full file system was not seen";
  } catch (const WriteError& e) {
    EXPECT_EQ(e.error_number(), ENOSPC);
  }
  fs::remove(tiny.file("fill"));
  ASSERT_EQ(::mount("tmpfs", tiny.path().c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, "size=64k"), 0);
  try {
    check_writable(tiny.file("x.yaml"));
    FAIL() << "a read-only file system was not seen";
  } catch (const WriteError& e) {
    EXPECT_EQ(std::string(e.what()), tiny.file("x.yaml") + ": Read-only file system");
  }
}

}  // namespace
