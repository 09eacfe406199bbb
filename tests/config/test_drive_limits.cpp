// What the drives cannot honour is refused at load, with file:line: key:
// a position beyond the INTEGER32 of 0x607A/0x6064, fractional counts, a
// cycle rate 0x60C2 cannot express, a rated torque 0x6076 cannot hold, a
// torque the 16-bit per-mille objects cannot carry, CST gains too fast for
// the cycle rate.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "lindelta/config/load.hpp"
#include "shipped_yaml.hpp"

using namespace lindelta;

namespace {

const std::string& kYaml = test::kShippedYaml;
using test::line_of;
using test::shipped;
using test::with;

void expect_refused(const std::string& y, int line, const std::string& where, const std::vector<std::string>& what) {
  try {
    parse_setup(y, kYaml);
    ADD_FAILURE() << "accepted; expected " << where;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.where(), where) << e.what();
    for (const std::string& w : what) EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
  }
}

TEST(DriveLimits, ShippedConfigPasses) { EXPECT_NO_THROW(parse_setup(shipped(), kYaml)); }

TEST(DriveLimits, RailTravelMustFitInt32Counts) {
  // 2^32 counts/rev on a 31 mm pulley: 0.6 m from home is 1.3e10 counts.
  const std::string y = with("- node_id: 2", "counts_per_rev: 1048576", "counts_per_rev: 4294967296");
  expect_refused(y, line_of(y, "- node_id: 2", "counts_per_rev"), "axes[1].counts_per_rev",
                 {"rail_2's travel [0.3, 0.9] m", "1.32303e+10 counts", "beyond the 32-bit 0x607A/0x6064", "at most 697140281 counts per revolution"});
  // Just inside: 2^31 − 1 counts at the far end of the travel is accepted.
  const double per_rev_max = 2147483647.0 / 0.6 * 2 * 3.14159265358979 * 0.031;
  const std::string ok = with("- node_id: 2", "counts_per_rev: 1048576",
                              "counts_per_rev: " + std::to_string(static_cast<long long>(per_rev_max * 0.999)));
  EXPECT_NO_THROW(parse_setup(ok, kYaml));
}

TEST(DriveLimits, CountsMustBeWhole) {
  const std::string y = with("- node_id: 1", "counts_per_rev: 1048576", "counts_per_rev: 4096.5");
  expect_refused(y, line_of(y, "- node_id: 1", "counts_per_rev"), "axes[0].counts_per_rev",
                 {"whole number of encoder counts", "4096.5"});
}

TEST(DriveLimits, CycleRateMustBeAnInterpolationPeriod) {
  for (const char* rate : {"1100", "300", "7"}) {
    const std::string y = with("controller:", "cycle_rate: 1000", std::string("cycle_rate: ") + rate);
    expect_refused(y, line_of(y, "controller:", "cycle_rate"), "controller.cycle_rate",
                   {"0x60C2", "cannot express", "nearest rates"});
  }
  for (const char* rate : {"1000", "500", "250", "800", "400", "100"}) {  // (above 1156 Hz the bus cannot carry it)
    const std::string y = with("controller:", "cycle_rate: 1000", std::string("cycle_rate: ") + rate);
    EXPECT_NO_THROW(parse_setup(y, kYaml)) << rate;  // CSP: the gains are not used
  }
}

TEST(DriveLimits, RatedTorqueMustNotRoundToZeroMilliNewtonMetres) {
  std::string y = with("- node_id: 3", "rated_torque: 0.64", "rated_torque: 0.0004");
  y = with("- node_id: 3", "max_torque: 1.91", "max_torque: 0.001", y);
  y = with("limits:", "torque: 1.91", "torque: 0.001", y);
  expect_refused(y, line_of(y, "- node_id: 3", "rated_torque"), "axes[2].rated_torque", {"0x6076", "rounds to 0"});
}

TEST(DriveLimits, MaxTorqueMustFitPerMilleInt16) {
  std::string y = with("- node_id: 1", "rated_torque: 0.64", "rated_torque: 0.01");
  expect_refused(y, line_of(y, "- node_id: 1", "max_torque"), "axes[0].max_torque", {"32.767 × rated_torque", "1.91"});
}

TEST(DriveLimits, CstGainsMustSuitTheCycleRate) {
  std::string y = with("controller:", "mode: csp", "mode: cst");
  EXPECT_NO_THROW(parse_setup(with("controller:", "cycle_rate: 1000", "cycle_rate: 500", y), kYaml));
  y = with("controller:", "cycle_rate: 1000", "cycle_rate: 250", y);
  expect_refused(y, line_of(y, "gains:", "kd:"), "controller.gains.kd", {"103 rad/s", "at least 458 Hz"});
  // Slower gains pass at the lower rate: kp 400, kd 40 cross over at 43 rad/s.
  y = with("gains:", "kp: [2500, 2500, 2500]", "kp: 400", y);
  y = with("gains:", "kd: [100, 100, 100]", "kd: 40", y);
  EXPECT_NO_THROW(parse_setup(y, kYaml));
}

}  // namespace
