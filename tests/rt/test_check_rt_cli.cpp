// `lindelta_ctrl check-rt --duration 2` as a user runs it: both rows of the
// latency table, ordered quantiles, 2000 wake-ups each, and every system fact
// with what to change.
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "run/ctrl_process.hpp"

namespace {

struct Row {
  double p50 = -1, p99 = -1, p999 = -1, max = -1;
  long long wakeups = -1;
};

// "  cyclictest  44.0  420.0  1080.0  5979.0  2000 ..." after the header line.
bool find_row(const std::vector<std::string>& lines, const std::string& name, Row& r) {
  bool table = false;
  for (const std::string& l : lines) {
    if (l.rfind("wake-up latency [us]", 0) == 0) table = true;
    if (!table || l.rfind("  " + name + " ", 0) != 0) continue;
    std::istringstream in(l.substr(2 + name.size()));
    return static_cast<bool>(in >> r.p50 >> r.p99 >> r.p999 >> r.max >> r.wakeups);
  }
  return false;
}

TEST(CheckRt, TwoSecondsPrintBothRowsAndTheSystem) {
  lindelta::test::CtrlProcess p({LINDELTA_CTRL, "check-rt", "--duration", "2"});
  p.wait_for("  memlock ", 30);  // the table comes at the end, after 2 s of silence
  const int status = p.wait();
  const std::string out = p.output();
  std::printf("%s", out.c_str());
  ASSERT_EQ(status, 0) << out;
  std::vector<std::string> lines;
  std::istringstream in(out);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  for (const char* name : {"cyclictest", "lindelta loop"}) {
    Row r;
    ASSERT_TRUE(find_row(lines, name, r)) << "no row '" << name << "'";
    EXPECT_EQ(r.wakeups, 2000) << name;
    EXPECT_GE(r.p50, 0.0) << name;
    EXPECT_LE(r.p50, r.p99) << name;
    EXPECT_LE(r.p99, r.p999) << name;
    EXPECT_LE(r.p999, r.max) << name;
    EXPECT_GT(r.max, 0.0) << name;        // a wake-up is never exactly on time
    EXPECT_LT(r.max, 2e6) << name;        // nor later than the whole check
  }
  // Each fact, then what to change (or that nothing needs to).
  for (const char* fact : {"kernel", "governor", "isolated CPUs", "rtprio", "memlock"}) {
    bool seen = false, advice = false;
    for (std::size_t i = 0; i + 1 < lines.size(); ++i)
      if (lines[i].rfind(std::string("  ") + fact + " ", 0) == 0) {
        seen = true;
        advice = lines[i + 1].find("-> ") != std::string::npos;
      }
    EXPECT_TRUE(seen) << fact;
    EXPECT_TRUE(advice) << fact << ": no '-> what to change' line";
  }
  EXPECT_NE(out.find("PREEMPT_RT"), std::string::npos);  // "PREEMPT_RT" or "not PREEMPT_RT"
  EXPECT_LT(p.seconds(), 20.0);
}

TEST(CheckRt, DurationOutOfRangeIsAUsageError) {
  lindelta::test::CtrlProcess p({LINDELTA_CTRL, "check-rt", "--duration", "0"});
  EXPECT_EQ(p.wait(), 2);
}

}  // namespace
