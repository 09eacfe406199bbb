// Two outputs of one command are never one file: the same name, a symlink,
// a hard link, a spelling with "..", one the other's NAME.tmp, or an output
// that is one of the inputs.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "lindelta/io/distinct_files.hpp"

using namespace lindelta::io;
namespace fs = std::filesystem;

namespace {

struct Dir {
  fs::path p = fs::temp_directory_path() / ("lindelta_distinct_" + std::to_string(::getpid()) + "_" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
  Dir() { fs::create_directories(p / "sub"); }
  ~Dir() { fs::remove_all(p); }
  std::string operator/(const char* n) const { return (p / n).string(); }
};

TEST(DistinctFiles, SameFileByNameLinkOrSpelling) {
  Dir d;
  std::ofstream(d / "a.csv") << "x";
  fs::create_symlink(d / "a.csv", d / "sym.csv");
  fs::create_hard_link(d / "a.csv", d / "hard.csv");
  EXPECT_TRUE(same_file(d / "a.csv", d / "sym.csv"));
  EXPECT_TRUE(same_file(d / "a.csv", d / "hard.csv"));
  EXPECT_TRUE(same_file(d / "a.csv", d / "sub/../a.csv"));
  EXPECT_TRUE(same_file(d / "new.csv", d / "sub/../new.csv"));  // neither exists yet
  EXPECT_FALSE(same_file(d / "a.csv", d / "b.csv"));
}

TEST(DistinctFiles, ClashesAreNamedWithTheirRoles) {
  Dir d;
  EXPECT_EQ(file_clash({{"--out", d / "p.csv"}, {"--scaling", d / "s.csv"}}, {{"the config", d / "c.yaml"}}), std::nullopt);
  EXPECT_EQ(file_clash({{"--out", d / "p.csv"}, {"--scaling", d / "sub/../p.csv"}}, {}),
            "--scaling " + (d / "sub/../p.csv") + " is the same file as --out " + (d / "p.csv") + ": one would replace the other");
  EXPECT_EQ(file_clash({{"--out", d / "p.csv"}, {"--scaling", d / "p.csv.tmp"}}, {}),
            "--scaling " + (d / "p.csv.tmp") + " and --out " + (d / "p.csv") + " clash: one is the other's temporary file (NAME.tmp)");
  EXPECT_EQ(file_clash({{"--out", d / "c.yaml"}}, {{"the config", d / "c.yaml"}}),
            "--out " + (d / "c.yaml") + " is the same file as the config " + (d / "c.yaml") + ", which it reads: writing it would destroy it");
}

}  // namespace
