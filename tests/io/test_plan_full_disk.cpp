// `plan` streams to disk: on a full disk or /dev/full it ends in a WriteError
// naming the file, and leaves no partial plan behind.
#include <gtest/gtest.h>

#include <filesystem>

#include "../support/tiny_fs.hpp"
#include "lindelta/config/load.hpp"
#include "lindelta/io/write_error.hpp"
#include "lindelta/trajectory/plan.hpp"

using namespace lindelta;

namespace {

Robot shipped_robot() { return load_setup(std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml").robot; }

TEST(PlanToDisk, DevFullIsAWriteError) {
  const SpiralPath path = *paper_trajectory("load-x");
  EXPECT_THROW(write_plan(shipped_robot(), path, 1000, path.duration(), "/dev/full"), io::WriteError);
}

TEST(PlanToDisk, FullFilesystemLeavesNoPartialPlan) {
  LINDELTA_TINY_FS(fs, "plan");
  const SpiralPath path = *paper_trajectory("load-x");
  const std::string out = fs.file("plan.csv");
  try {
    write_plan(shipped_robot(), path, 1000, path.duration(), out);  // ~1 MB of rows
    FAIL() << "the plan fit in 64 KiB";
  } catch (const io::WriteError& e) {
    EXPECT_EQ(std::string(e.what()), out + ": No space left on device");
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".tmp"));
}

TEST(PlanToDisk, StreamsTheSameRowsAsTheCollectedPlan) {
  const SpiralPath path = *paper_trajectory("spiral");
  const Robot robot = shipped_robot();
  std::vector<TorqueSample> samples;
  ASSERT_FALSE(plan_path(robot, path, 200, path.duration(), samples));
  const std::string a = ::testing::TempDir() + "/plan_stream.csv", b = ::testing::TempDir() + "/plan_collected.csv";
  const PlanWritten w = write_plan(robot, path, 200, path.duration(), a);
  write_plan_csv(b, samples);
  EXPECT_EQ(w.samples, samples.size());
  EXPECT_EQ(std::filesystem::file_size(a), std::filesystem::file_size(b));
  const PlanSummary s = summarize(samples);
  EXPECT_EQ(w.summary.peak_tau, s.peak_tau);
  EXPECT_EQ(w.summary.share_gravity, s.share_gravity);
}

TEST(PlanToDisk, RefusesAnAbsurdSampleCountBeforeWriting) {
  const SpiralPath path = *paper_trajectory("load-x");
  const std::string out = ::testing::TempDir() + "/never.csv";
  EXPECT_THROW(write_plan(shipped_robot(), path, 1e300, 1e10, out), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".tmp")) << "a header-only temporary file was left";
}

TEST(PlanToDisk, ACancelStopsTheRowsAndLeavesNoFile) {
  const SpiralPath path = *paper_trajectory("load-x");
  const std::string out = ::testing::TempDir() + "/cancelled.csv";
  std::atomic<bool> cancel{true};
  const PlanWritten w = write_plan(shipped_robot(), path, 1000, path.duration(), out, &cancel);
  EXPECT_TRUE(w.cancelled);
  EXPECT_EQ(w.samples, 0u);
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".tmp"));
  cancel = false;
  EXPECT_FALSE(write_plan(shipped_robot(), path, 1000, path.duration(), out, &cancel).cancelled);
  EXPECT_TRUE(std::filesystem::exists(out));
  std::filesystem::remove(out);
}

}  // namespace
