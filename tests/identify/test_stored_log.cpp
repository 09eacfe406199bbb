// A stored log as a regression test: 6 s of an excitation run on the
// simulated hidden machine (test::hidden_machine, 5 mN·m torque noise; made by
// the simulated rig of test_identify_sim, the path rows of run.csv kept, the
// columns identification reads). fit() must reproduce data/expected.txt, the
// result of this code when the log was stored, and stay within 4 σ of the
// machine. If identification changes on purpose, regenerate expected.txt with
//   LINDELTA_WRITE_EXPECTED=1 build/tests/identify/test_stored_log
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>

#include "lindelta/config/load.hpp"
#include "lindelta/identify/identify.hpp"
#include "synthetic_log.hpp"

using namespace lindelta;
using namespace lindelta::identify;

namespace {
const std::string kData = std::string(LINDELTA_SOURCE_DIR) + "/tests/identify/data";
}

TEST(StoredLog, ReproducesTheStoredIdentification) {
  const lindelta::Setup model = load_setup(std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml");
  const RunLog log = read_run_log(kData + "/sim-excitation");
  EXPECT_EQ(log.rows.size(), 6000u);
  EXPECT_EQ(log.payload, 0.0);
  const Identification id = fit(model.robot, {log}, {});
  EXPECT_EQ(id.base.rank, kNumDynParams);
  if (std::getenv("LINDELTA_WRITE_EXPECTED")) {
    std::ofstream out(kData + "/expected.txt");
    out.precision(17);
    for (const Estimate& e : id.estimates) out << e.name << " " << e.value << " " << e.stddev << "\n";
  }
  std::map<std::string, std::pair<double, double>> expected;
  std::ifstream in(kData + "/expected.txt");
  std::string name;
  double value, sd;
  while (in >> name >> value >> sd) expected[name] = {value, sd};
  ASSERT_EQ(expected.size(), static_cast<std::size_t>(kNumDynParams));
  const Robot truth = test::hidden_machine(model.robot);
  DynParams t = dyn_params(truth);
  t[0] = truth.m_p;
  for (const Estimate& e : id.estimates) {
    SCOPED_TRACE(e.name);
    EXPECT_NEAR(e.value, expected[e.name].first, 1e-7 * std::abs(expected[e.name].first));
    EXPECT_NEAR(e.stddev, expected[e.name].second, 1e-6 * expected[e.name].second);
    EXPECT_LT(std::abs(e.value - t[e.index]), 4 * e.stddev);  // 6 s: the 2 % bounds need the longer run
  }
}
