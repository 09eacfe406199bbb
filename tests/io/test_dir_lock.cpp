// One process at a time in a folder: the second is refused at once and told
// the holder's pid, the lock ends with its holder (also when it is killed),
// and no lock file is left in the folder.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "lindelta/io/dir_lock.hpp"
#include "lindelta/io/write_error.hpp"

using namespace lindelta::io;
namespace fs = std::filesystem;

namespace {

struct Dir {
  fs::path p = fs::temp_directory_path() / ("lindelta_lock_" + std::to_string(::getpid()) + "_" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
  Dir() { fs::create_directories(p); }
  ~Dir() { fs::remove_all(p); }
};

TEST(DirLock, SecondLockIsRefusedNamingTheHolder) {
  Dir d;
  DirLock first(d.p.string());
  ASSERT_TRUE(first.locked()) << first.warning();
  try {
    DirLock second(d.p.string());  // another open file description, even in this process
    FAIL() << "locked twice";
  } catch (const DirInUse& e) {
    ASSERT_TRUE(e.holder().has_value());
    EXPECT_EQ(*e.holder(), ::getpid());
    EXPECT_EQ(std::string(e.what()), d.p.string() + ": in use by another process (pid " + std::to_string(::getpid()) + ")");
  }
  first.release();
  DirLock again(d.p.string());
  EXPECT_TRUE(again.locked());
  EXPECT_TRUE(fs::is_empty(d.p)) << "a lock file was left";
}

TEST(DirLock, ALockDiesWithItsProcess) {
  Dir d;
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  if (child == 0) {
    DirLock mine(d.p.string());
    const char c = 'x';
    (void)!::write(ready[1], &c, 1);
    ::pause();  // until killed
    ::_exit(0);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  try {
    DirLock mine(d.p.string());
    FAIL() << "the child's lock was not seen";
  } catch (const DirInUse& e) {
    EXPECT_EQ(e.holder(), std::optional<pid_t>(child));
  }
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  EXPECT_TRUE(DirLock(d.p.string()).locked());
  ::close(ready[0]);
  ::close(ready[1]);
}

TEST(DirLock, AFolderThatIsNotThereIsAWriteError) {
  EXPECT_THROW(DirLock("/nonexistent/lindelta/folder"), WriteError);
}

}  // namespace
