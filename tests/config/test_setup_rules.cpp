// Combinations of keys that make a confirmed stop impossible, or the control
// meaningless, are refused at load with file:line: key: (src/config/
// setup_rules.cpp, docs/configuration.md): the standstill window against its
// timeout, the heartbeat timeout against the cycle, supervision times shorter
// than their cycles, an encoder too coarse for the following-error window or
// for standstill, a bus that cannot carry the cycle, node id 127, friction no
// motor overcomes, a URDF that is a folder or a device. The times and speeds
// in the messages are checked against an α-β-γ tracker written out here from
// its recurrence, independently of lindelta::VelocityEstimator.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "lindelta/config/load.hpp"
#include "shipped_yaml.hpp"

using namespace lindelta;

namespace {

const std::string& kYaml = test::kShippedYaml;
using test::line_of;
using test::shipped;
using test::with;

std::string refusal(const std::string& y) {
  try {
    parse_setup(y, kYaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void expect_refused(const std::string& y, int line, const std::string& where, const std::vector<std::string>& what) {
  try {
    parse_setup(y, kYaml);
    ADD_FAILURE() << "accepted; expected " << where;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), kYaml);
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.where(), where) << e.what();
    for (const std::string& w : what) EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << w << "\n" << e.what();
  }
}

// The run's speed estimate, from its recurrence: a triple pole at 0.04 × rate.
struct Tracker {
  double dt, al, be, ga, d = 0, v = 0, a = 0;
  explicit Tracker(double rate) : dt(1 / rate) {
    const double x = 2 * std::numbers::pi * 0.04;
    al = 3 * x, be = 3 * x * x, ga = x * x * x / 2;
  }
  void step(double pos) {
    const double p = d + v * dt + a * dt * dt / 2, r = pos - p;
    d = p + al * r;
    v += a * dt + be / dt * r;
    a += 2 * ga / (dt * dt) * r;
  }
};

// Seconds from an instant stop at v0 until the estimate is below `thr` for `n` cycles.
double confirm_time(double rate, double v0, double thr, int n) {
  Tracker t(rate);
  t.v = v0;
  for (int k = 1, still = 0;; ++k) {
    t.step(0);
    still = std::abs(t.v) < thr ? still + 1 : 0;
    if (still >= n) return k / rate;
  }
}

double one_count_peak(double rate, double q) {
  Tracker t(rate);
  double peak = 0;
  for (int k = 0; k < 2000; ++k) t.step(q), peak = std::max(peak, std::abs(t.v));
  return peak;
}

std::string g6(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// The shipped config at 10 Hz with what that rate needs besides the standstill.
std::string at_10_hz() {
  std::string y = with("controller:", "cycle_rate: 1000 ", "cycle_rate: 10 ");
  y = with("following_error:", "time: 0.01 ", "time: 0.1 ", y);
  y = with("bus:", "heartbeat_timeout: 0.15", "heartbeat_timeout: 0.2", y);
  return with("lifecycle:", "settle_time: 0.01 ", "settle_time: 0.1 ", y);
}

TEST(SetupRules, ShippedConfigPassesAtTheRatesItIsMeantFor) {
  EXPECT_NO_THROW(parse_setup(shipped(), kYaml));
  for (const char* rate : {"100", "200", "250", "400", "500", "800"})
    EXPECT_EQ(refusal(with("controller:", "cycle_rate: 1000 ", std::string("cycle_rate: ") + rate + " ")), "") << rate;
  EXPECT_NO_THROW(load_setup(std::string(LINDELTA_SOURCE_DIR) + "/config/demo/machine.yaml"));
}

TEST(SetupRules, StandstillWindowThatOutlastsItsTimeoutIsRefused) {
  // The turn-2 probe: 10 Hz, 20 cycles of rest = 2 s, but 1 s to confirm them.
  const std::string y = at_10_hz();
  const double need = confirm_time(10, 1.0, 0.002, 20);
  EXPECT_NEAR(need, 6.3, 1e-9);  // the tracker's lag at 10 Hz, plus the 2 s window
  expect_refused(y, line_of(y, "lifecycle:", "standstill_timeout"), "lifecycle.standstill_timeout",
                 {"can never be confirmed", "controller.cycle_rate 10 Hz (line 14)", "standstill_cycles 20 (line",
                  "only " + g6(need) + " s after the stop command", "at least 6.3 s"});
  EXPECT_EQ(refusal(with("lifecycle:", "standstill_timeout: 1.0 ", "standstill_timeout: 6.3 ", y)), "");
  // At 1 kHz the same window is confirmed in 63 ms: a 50 ms timeout is refused, 70 ms accepted.
  EXPECT_NEAR(confirm_time(1000, 1.0, 0.002, 20), 0.063, 1e-9);
  const std::string fast = with("lifecycle:", "standstill_timeout: 1.0 ", "standstill_timeout: 0.05 ");
  expect_refused(fast, line_of(fast, "lifecycle:", "standstill_timeout"), "lifecycle.standstill_timeout",
                 {"only 0.063 s", "even if the drive stopped at once"});
  EXPECT_EQ(refusal(with("lifecycle:", "standstill_timeout: 1.0 ", "standstill_timeout: 0.07 ")), "");
}

TEST(SetupRules, QuickStopRampCountsTowardsTheStandstillTimeout) {
  // 1 m/s at 2 m/s² is a 0.5 s ramp before the window even starts.
  std::string y = with("drives:", "quick_stop_deceleration: 0 ", "quick_stop_deceleration: 2 ");
  y = with("lifecycle:", "standstill_timeout: 1.0 ", "standstill_timeout: 0.5 ", y);
  expect_refused(y, line_of(y, "lifecycle:", "standstill_timeout"), "lifecycle.standstill_timeout",
                 {"with the quick stop ramp of drives.quick_stop_deceleration 2 m/s² (line"});
  EXPECT_EQ(refusal(with("lifecycle:", "standstill_timeout: 0.5 ", "standstill_timeout: 0.7 ", y)), "");
}

TEST(SetupRules, HeartbeatTimeoutMustCoverThePeriodPlusACycle) {
  // The turn-2 remnant: 10 Hz with a 51 ms timeout was accepted, then "heartbeat lost".
  std::string y = with("controller:", "cycle_rate: 1000 ", "cycle_rate: 10 ");
  y = with("bus:", "heartbeat_timeout: 0.15", "heartbeat_timeout: 0.051", y);
  expect_refused(y, line_of(y, "bus:", "heartbeat_timeout"), "bus.heartbeat_timeout",
                 {"0.051 s", "controller.cycle_rate 10 Hz (line 14)", "0.15 s apart", "more than 0.15 s"});
  // At 1 kHz: 50 ms + 1 ms; 52 ms is the least whole-ms timeout that keeps.
  const std::string k1 = with("bus:", "heartbeat_timeout: 0.15", "heartbeat_timeout: 0.051");
  expect_refused(k1, line_of(k1, "bus:", "heartbeat_timeout"), "bus.heartbeat_timeout", {"more than 0.051 s"});
  EXPECT_EQ(refusal(with("bus:", "heartbeat_timeout: 0.15", "heartbeat_timeout: 0.052")), "");
}

TEST(SetupRules, SupervisionTimesShorterThanTheirCyclesAreRefused) {
  struct Case {
    const char *anchor, *from, *to, *where, *why;
  };
  for (const Case& c : std::vector<Case>{
           {"following_error:", "time: 0.01 ", "time: 0.0005 ", "controller.following_error.time", "shorter than 1 cycle (0.001 s"},
           {"following_error:", "time: 0.01 ", "time: 0 ", "controller.following_error.time", "checked once a cycle"},
           {"lifecycle:", "feedback_timeout: 0.5 ", "feedback_timeout: 0.0015 ", "lifecycle.feedback_timeout", "2 cycles (0.002 s"},
           {"lifecycle:", "settle_time: 0.01 ", "settle_time: 0.0004 ", "lifecycle.settle_time", "would silently mean one cycle"},
           {"lifecycle:", "enable_timeout: 2.0 ", "enable_timeout: 0.003 ", "lifecycle.enable_timeout", "three CiA 402 transitions"},
           {"lifecycle:", "disable_timeout: 0.5 ", "disable_timeout: 0.001 ", "lifecycle.disable_timeout", "2 cycles (0.002 s"}}) {
    const std::string y = with(c.anchor, c.from, c.to);
    expect_refused(y, line_of(y, c.anchor, c.to), c.where,
                   {c.why, "controller.cycle_rate 1000 Hz (line 14)"});
  }
  // At 50 Hz the shipped 10 ms following-error time is shorter than the 20 ms cycle.
  const std::string y = with("controller:", "cycle_rate: 1000 ", "cycle_rate: 50 ");
  expect_refused(y, line_of(y, "following_error:", "time: 0.01"), "controller.following_error.time", {"0.02 s"});
  EXPECT_EQ(refusal(with("lifecycle:", "settle_time: 0.01 ", "settle_time: 0 ")), "");
}

TEST(SetupRules, EncoderTooCoarseForTheControlIsRefused) {
  // The turn-2 remnant: 1 count per revolution ran, 324 mm off, then "singular configuration".
  std::string y = with("- node_id: 2", "counts_per_rev: 1048576", "counts_per_rev: 1");
  const double q = 2 * std::numbers::pi * 0.031;
  expect_refused(y, line_of(y, "- node_id: 2", "counts_per_rev"), "axes[1].counts_per_rev",
                 {"one count of axes[1].counts_per_rev 1 (line", g6(q * 1e3) + " mm", "controller.following_error.window",
                  "at least " + g6(std::ceil(q * 10 / 0.004)) + " counts"});
  // 4096 counts: within the window, but one count of dither reads 10 mm/s > 2 mm/s of standstill.
  y = with("- node_id: 3", "counts_per_rev: 1048576", "counts_per_rev: 4096");
  const double dither = one_count_peak(1000, q / 4096);
  EXPECT_NEAR(dither, 0.0102, 1e-4);
  expect_refused(y, line_of(y, "- node_id: 3", "counts_per_rev"), "axes[2].counts_per_rev",
                 {"reads up to " + g6(dither) + " m/s", "lifecycle.standstill_velocity 0.002 m/s (line",
                  "standstill could never be confirmed"});
  // ... which a larger standstill speed accepts; so does a 17-bit encoder as it is.
  EXPECT_EQ(refusal(with("lifecycle:", "standstill_velocity: 0.002", "standstill_velocity: 0.011", y)), "");
  EXPECT_EQ(refusal(with("- node_id: 3", "counts_per_rev: 1048576", "counts_per_rev: 131072")), "");
}

TEST(SetupRules, BusThatCannotCarryTheCycleIsAConfigError) {
  std::string y = with("controller:", "cycle_rate: 1000 ", "cycle_rate: 10000 ");
  y = with("bus:", "bitrate: 1000000", "bitrate: 125000", y);
  // Six 8-byte PDOs of 135 bits (worst-case stuffing) and a SYNC of 55: 865 bits, 69 × the bus at 10 kHz.
  expect_refused(y, 14, "controller.cycle_rate", {"865 bits", "6920 %", "bus.bitrate 125000 bit/s (line", "at most 144 Hz"});
}

TEST(SetupRules, NodeId127IsTheControllersOwn) {
  const std::string y = with("- node_id: 2", "node_id: 2", "node_id: 127");
  expect_refused(y, line_of(y, "axes:", "node_id: 127"), "axes[1].node_id", {"0x77F", "give 1..126"});
}

TEST(SetupRules, FrictionNoMotorOvercomesIsAConfigError) {
  // The turn-2 remnant: 100 N·m of friction ended as "inconsistent slider positions".
  std::string y = with("- node_id: 1", "coulomb: 0.0", "coulomb: 100");
  expect_refused(y, line_of(y, "- node_id: 1", "friction:"), "axes[0].friction.coulomb", {"100 N·m", "1.91 N·m"});
  // Viscous friction counts at the velocity limit: 0.06 N·m·s/rad × 32.3 rad/s = 1.94 N·m.
  y = with("- node_id: 3", "viscous: 0.0", "viscous: 0.06");
  expect_refused(y, line_of(y, "- node_id: 3", "friction:"), "axes[2].friction.viscous", {"1.93548 N·m", "32.2581 rad/s"});
  EXPECT_EQ(refusal(with("- node_id: 3", "coulomb: 0.0", "coulomb: 0.5")), "");
  // The simulated machine's own friction too.
  y = with("sim:", "friction: false", "friction: true");
  y = with("sim:", "friction_coulomb: 0.0", "friction_coulomb: 100", y);
  expect_refused(y, line_of(y, "sim:", "friction_coulomb"), "sim.friction_coulomb", {"simulated machine", "100 N·m"});
}

TEST(SetupRules, UrdfThatIsAFolderOrADeviceSaysWhatItIs) {
  std::string y = with("robot:", "urdf: lindelta.urdf", "urdf: /tmp");
  expect_refused(y, 7, "robot.urdf", {"'/tmp' is a directory, not a regular file"});
  y = with("robot:", "urdf: lindelta.urdf", "urdf: /dev/zero");
  expect_refused(y, 7, "robot.urdf", {"'/dev/zero' is a character device, not a regular file"});
}

}  // namespace
