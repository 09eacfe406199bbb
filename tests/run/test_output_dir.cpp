// `run --out DIR`: a new or empty folder, or --force over an earlier run's
// files only; anything else is refused before the bus is touched.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "lindelta/run/exit_status.hpp"
#include "lindelta/run/output_dir.hpp"

namespace fs = std::filesystem;
using namespace lindelta::run;

namespace {

struct Dir {
  fs::path p = fs::temp_directory_path() / ("lindelta_outdir_" + std::to_string(::getpid()) + "_" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
  Dir() { fs::remove_all(p); }
  ~Dir() { fs::remove_all(p); }
  void put(const std::string& name) const { std::ofstream(p / name) << "x\n"; }
};

ExitStatus status_of(const std::string& dir, bool force) {
  try {
    (void)prepare_output_dir(dir, force);
    return ExitStatus::Ok;
  } catch (const StatusError& e) {
    return e.status();
  }
}

TEST(OutputDir, ANewFolderIsCreated) {
  Dir d;
  (void)prepare_output_dir((d.p / "a" / "b").string(), false);
  EXPECT_TRUE(fs::is_directory(d.p / "a" / "b"));
}

TEST(OutputDir, AnEarlierRunIsRefusedWithoutForceAndClearedWithIt) {
  Dir d;
  fs::create_directories(d.p);
  for (const char* f : {"run.csv", "report.txt", "report.json", "torque.png"}) d.put(f);
  EXPECT_EQ(status_of(d.p.string(), false), ExitStatus::Usage);
  EXPECT_TRUE(fs::exists(d.p / "report.txt"));  // refused: nothing touched
  EXPECT_EQ(status_of(d.p.string(), true), ExitStatus::Ok);
  EXPECT_TRUE(fs::is_empty(d.p));
}

TEST(OutputDir, OtherFilesAreNeverRemovedEvenWithForce) {
  Dir d;
  fs::create_directories(d.p);
  d.put("report.txt");
  d.put("notes.md");
  try {
    (void)prepare_output_dir(d.p.string(), true);
    FAIL();
  } catch (const StatusError& e) {
    EXPECT_EQ(e.status(), ExitStatus::Usage);
    EXPECT_NE(std::string(e.what()).find("'notes.md'"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(d.p / "notes.md"));
  EXPECT_TRUE(fs::exists(d.p / "report.txt"));
}

TEST(OutputDir, AFileIsNotAFolder) {
  Dir d;
  fs::create_directories(d.p);
  d.put("plain");
  EXPECT_EQ(status_of((d.p / "plain").string(), true), ExitStatus::Usage);
  EXPECT_EQ(status_of("", true), ExitStatus::Usage);
}

}  // namespace
