// The record's parts: streaming statistics against a two-pass computation,
// --record choices, and a logger that cannot write.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "lindelta/io/write_error.hpp"
#include "lindelta/run/record.hpp"
#include "lindelta/run/torque_stats.hpp"

using namespace lindelta;
using namespace lindelta::run;

namespace {

// Two-pass reference: means first, then centred sums.
double pearson(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < x.size(); ++k) mx += x[k], my += y[k];
  mx /= static_cast<double>(x.size());
  my /= static_cast<double>(y.size());
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxy += (x[k] - mx) * (y[k] - my);
    sxx += (x[k] - mx) * (x[k] - mx);
    syy += (y[k] - my) * (y[k] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

TEST(TorqueStats, MatchesATwoPassComputationOnAnOffsetSignal) {
  // A torque with a large constant part and a small varying one: the case
  // where Σxy/n − x̄ȳ loses its digits.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 1e-4);
  TorqueStats path(Span::Path), motion(Span::Motion);
  std::vector<double> x, y;
  double e2 = 0, peak = 0;
  for (int k = 0; k < 200000; ++k) {
    CycleRecord r;
    r.segment = k % 10 == 0 ? Segment::Hold : Segment::Path;
    const double model = 1000.0 + 1e-3 * std::sin(1e-3 * k);
    const double meas = model + noise(rng);
    r.tau_model = Vec3::Constant(model);
    r.tau_meas = Vec3::Constant(meas);
    r.d_ref = Vec3::Constant(0.1);
    r.d = Vec3::Constant(0.1 - 2e-5);
    path.add(r);
    motion.add(r);
    if (r.segment != Segment::Path) continue;
    x.push_back(model);
    y.push_back(meas);
    e2 += (meas - model) * (meas - model);
    peak = std::max(peak, std::abs(meas - model));
  }
  const TorqueComparison c = path.result();
  EXPECT_EQ(c.samples, static_cast<int>(x.size()));
  EXPECT_EQ(motion.result().samples, static_cast<int>(x.size()));  // Hold is in neither span
  EXPECT_NEAR(c.correlation[0], pearson(x, y), 1e-9);
  EXPECT_GT(c.correlation[0], 0.9);
  EXPECT_NEAR(c.rms_diff[1], std::sqrt(e2 / static_cast<double>(x.size())), 1e-12);
  EXPECT_DOUBLE_EQ(c.peak_diff[2], peak);
  EXPECT_NEAR(c.rms_model[0], 1000.0, 1e-3);
  EXPECT_NEAR(c.rms_tracking[0], 2e-5, 1e-12);
  EXPECT_NEAR(c.peak_tracking[0], 2e-5, 1e-12);
}

TEST(RecordChoice, ParsesAllPathAndEveryN) {
  std::string why;
  EXPECT_EQ(parse_record_choice("all", why)->kind, RecordChoice::Kind::All);
  EXPECT_EQ(parse_record_choice("path", why)->kind, RecordChoice::Kind::Path);
  const auto every = parse_record_choice("every=10", why);
  ASSERT_TRUE(every);
  EXPECT_EQ(every->every, 10u);
  EXPECT_EQ(every->describe(), "every=10");
  CycleRecord r;
  r.cycle = 20;
  EXPECT_TRUE(every->wants(r));
  r.cycle = 21;
  EXPECT_FALSE(every->wants(r));
  for (const char* bad : {"", "every=", "every=0", "every=-1", "every=1e3", "every=99999999", "ALL", "every=nan"}) {
    EXPECT_FALSE(parse_record_choice(bad, why)) << bad;
    EXPECT_FALSE(why.empty());
  }
}

TEST(RecordLogger, AFileThatCannotTakeEvenTheHeaderFailsAtOnce) {
  EXPECT_THROW(RecordLogger("/dev/full", 16), io::WriteError);
  EXPECT_THROW(RecordLogger("/nonexistent-folder/run.csv", 16), io::WriteError);
}

TEST(RecordLogger, CountsWhatItWroteAndWhatItSaw) {
  const std::string file = ::testing::TempDir() + "/record_every.csv";
  RecordChoice every3;
  every3.kind = RecordChoice::Kind::Every;
  every3.every = 3;
  RecordLogger log(file, 1 << 12, false, every3);
  for (std::uint64_t k = 1; k <= 1000; ++k) {
    CycleRecord r;
    r.cycle = k;
    ASSERT_TRUE(log.push(r));
  }
  log.finish();
  EXPECT_FALSE(log.failed());
  EXPECT_STREQ(log.error(), "");
  EXPECT_EQ(log.rows_seen(), 1000u);
  EXPECT_EQ(log.rows_written(), 333u);
  EXPECT_TRUE(log.rows().empty());  // nothing kept in memory
}

}  // namespace
