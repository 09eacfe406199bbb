// A real, tiny filesystem for disk-full tests: a 64 KiB tmpfs mounted on a
// fresh folder (needs root, as CI and the build machines run). Where it cannot
// be mounted the test fails; only a developer running as a normal user
// (not root, no CI variable) gets a skip, with the reason.
#pragma once
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

namespace lindelta::test {

class TinyFs {
 public:
  explicit TinyFs(const std::string& tag, const char* size = "64k") {
    path_ = std::filesystem::temp_directory_path() / ("lindelta_tinyfs_" + tag + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(path_);
    const std::string opts = std::string("size=") + size;
    if (::mount("tmpfs", path_.c_str(), "tmpfs", 0, opts.c_str()) == 0) {
      mounted_ = true;
    } else {
      why_ = std::string("cannot mount a tmpfs on ") + path_.string() + ": " + std::strerror(errno);
    }
  }
  ~TinyFs() {
    if (mounted_) ::umount2(path_.c_str(), MNT_DETACH);
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TinyFs(const TinyFs&) = delete;
  TinyFs& operator=(const TinyFs&) = delete;

  bool mounted() const { return mounted_; }
  const std::string& why() const { return why_; }
  // Only a non-root developer outside CI (and outside tools/test.sh) may skip.
  static bool may_skip() {
    return ::geteuid() != 0 && std::getenv("CI") == nullptr && std::getenv("LINDELTA_NO_SKIP") == nullptr;
  }
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
  bool mounted_ = false;
  std::string why_;
};

}  // namespace lindelta::test

// In a TEST body: mounts `fs`, or fails (skips only where TinyFs::may_skip()).
#define LINDELTA_TINY_FS(fs, tag)                                          \
  ::lindelta::test::TinyFs fs(tag);                                        \
  if (!fs.mounted()) {                                                     \
    if (::lindelta::test::TinyFs::may_skip()) GTEST_SKIP() << fs.why();    \
    FAIL() << fs.why();                                                    \
  }
