// `identify` as a hostile user runs it: --out on a read-only and on a full
// file system, a disk that fills while the validation record is written,
// --validate of a run that never moved, payload_kg .nan and "abc" in a run's
// report.json. Check first, write last: exit 8 naming the file and the
// system's reason, exit 5 for a refused input, and no file left behind.
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <filesystem>

#include "../support/tiny_fs.hpp"
#include "cli.hpp"

using namespace lindelta::test;
namespace fs = std::filesystem;

namespace {

const std::string kCtrl = LINDELTA_CTRL;
const std::string kConfig = std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml";
const std::string kRun = std::string(LINDELTA_SOURCE_DIR) + "/tests/identify/data/sim-excitation";

std::vector<std::string> identify(const std::string& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> a{kCtrl, "identify", kRun, "--config", kConfig, "--out", out, "--no-plot"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

void expect_one_line(const CliResult& r, int status, const std::string& text) {
  EXPECT_FALSE(r.hung);
  EXPECT_EQ(r.status, status) << r.err;  // never -6 (SIGABRT)
  EXPECT_EQ(r.err_lines(), 1) << r.err;
  EXPECT_NE(r.err.find(text), std::string::npos) << "no '" << text << "' in: " << r.err;
}

// A copy of the stored excitation run with `from` replaced by `to` in one of its files.
std::string edited_run(const TestDir& d, const std::string& name, const std::string& file, const std::string& from,
                       const std::string& to) {
  fs::create_directories(d.path / name);
  for (const char* f : {"run.csv", "report.json"}) {
    std::string text = read_all(kRun + "/" + f);
    if (file == f)
      for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
        text.replace(at, from.size(), to);
    std::ofstream(d.path / name / f) << text;
  }
  return d / name;
}

TEST(IdentifyOutputs, ReadOnlyFileSystemIsExit8BeforeAnyWork) {
  LINDELTA_TINY_FS(tiny, "id_ro");
  ASSERT_EQ(::mount("tmpfs", tiny.path().c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, "size=64k"), 0) << std::strerror(errno);
  const CliResult r = run_cli(identify(tiny.file("ID.yaml"), {"--validate", kRun}));
  expect_one_line(r, 8, "cannot write " + tiny.file("ID.yaml") + ": Read-only file system");
  EXPECT_EQ(r.out.find("regressor"), std::string::npos) << "it fitted first: " << r.out;
  EXPECT_TRUE(fs::is_empty(tiny.path()));
}

TEST(IdentifyOutputs, FullFileSystemIsExit8AndLeavesNothing) {
  LINDELTA_TINY_FS(tiny, "id_full");
  {
    std::ofstream fill(tiny.file("fill"), std::ios::binary);
    const std::string block(4096, 'x');
    for (int k = 0; k < 64 && fill.write(block.data(), block.size()); ++k) {
    }
  }
  const CliResult r = run_cli(identify(tiny.file("sub/ID.yaml")));
  expect_one_line(r, 8, "cannot write " + tiny.file("sub/ID.yaml") + ": No space left on device");
  EXPECT_EQ(fs::directory_iterator(tiny.path())->path().filename(), "fill");
  EXPECT_EQ(std::distance(fs::directory_iterator(tiny.path()), fs::directory_iterator()), 1);
}

TEST(IdentifyOutputs, DiskFillingDuringTheValidationRecordIsExit8NotAnAbort) {
  // 64 KiB take ID.yaml and ID.urdf but not the ~250 KB validation record.
  LINDELTA_TINY_FS(tiny, "id_fills");
  const CliResult r = run_cli(identify(tiny.file("ID.yaml"), {"--validate", kRun}));
  expect_one_line(r, 8, "cannot write " + tiny.file("ID-validate.csv") + ": No space left on device");
  EXPECT_TRUE(fs::is_empty(tiny.path())) << "ID.yaml, ID.urdf or a .tmp was left";
}

TEST(IdentifyOutputs, ValidatingARunThatNeverMovedIsRefusedBeforeWriting) {
  TestDir d("id_still");
  const std::string still = edited_run(d, "still", "run.csv", ",path,", ",hold,");
  const CliResult r = run_cli(identify(d / "id/ID.yaml", {"--validate", still}));
  expect_one_line(r, 5, "identify: " + still + "/run.csv: no motion rows (phase approach, path or stop): the robot did not move");
  EXPECT_FALSE(fs::exists(d / "id")) << d.listing("id");
}

TEST(IdentifyOutputs, PayloadThatIsNotAFiniteNumberIsRefusedWithItsLine) {
  TestDir d("id_payload");
  for (const char* bad : {".nan", "\"abc\"", "-1", "1e9"}) {
    const std::string run = edited_run(d, "bad", "report.json", "\"payload_kg\": 0", std::string("\"payload_kg\": ") + bad);
    const CliResult r = run_cli({kCtrl, "identify", run, "--config", kConfig, "--out", d / "id/ID.yaml", "--no-plot"});
    expect_one_line(r, 5, "identify: " + run + "/report.json:2: payload_kg: must be a finite number in [0, 1000] kg");
    EXPECT_EQ(r.err.find("yaml-cpp"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(d / "id")) << bad;
  }
}

TEST(IdentifyOutputs, OutThatIsTheModelsConfigIsRefused) {
  TestDir d("id_clash");
  const std::string config = edited_config(d, "model.yaml", {});
  const std::string before = read_all(config);
  const CliResult r = run_cli({kCtrl, "identify", kRun, "--config", config, "--out", d / "lindelta.yaml", "--no-plot"});
  // ID.urdf beside --out would be the model's URDF.
  expect_one_line(r, 2, "--out's URDF " + (d / "lindelta.urdf") + " is the same file as its URDF");
  EXPECT_EQ(read_all(config), before);
  EXPECT_EQ(d.listing(), "lindelta.urdf model.yaml");
}

TEST(IdentifyOutputs, AWholeIdentificationWritesItsThreeFilesAndNoTemporaryOne) {
  TestDir d("id_ok");
  const CliResult r = run_cli(identify(d / "id/ID.yaml", {"--validate", kRun}));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(d.listing("id"), "ID-validate.csv ID.urdf ID.yaml");
}

}  // namespace
