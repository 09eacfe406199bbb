// The master's homing (canopen/homing.hpp) against the simulated drives'
// mode 6 on the in-process bus: every method lindelta knows, and each way a
// drive's homing goes wrong (instant completion, no bit 12, bit 13, no
// switch, a fault or a signal mid-homing). Prints the table the issue asks
// for: method x behaviour -> outcome, time, final state.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "lindelta/canopen/pdo.hpp"
#include "lindelta/sim/fault_script.hpp"
#include "rig.hpp"

using namespace lindelta;
using namespace lindelta::canopen;
using lindelta::test::Rig;
using lindelta::test::rig_config;

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;
constexpr double kStart = 3.0;      // [rad] each motor's angle at power-up
constexpr double kHome = 1.0;       // [rad] the home switch's edge
constexpr double kLow = -4.0, kHigh = 6.0;         // limit switches
constexpr double kHardLow = -5.0, kHardHigh = 8.0; // the built-in motor's mechanical ends
constexpr double kIndex = 0.3;      // an index pulse at 0.3 + 2πk

// Where each method's home position is on this rail, starting at kStart.
double expected_home(int method) {
  switch (method) {
    case 17: return kLow;
    case 18: return kHigh;
    case 19: case 20: case 21: case 22: return kHome;
    case 33: return kIndex;             // the first index below the start
    case 34: return kIndex + kTwoPi;    // ... above it
    case 35: case 37: return kStart;    // where it stands
    case -1: return kIndex;             // hard stop at -5, then the first index above it
    case -2: return kIndex + kTwoPi;    // hard stop at 8, then the first index below it
  }
  return NAN;
}

sim::DriveParams homing_drive(int node, int method) {
  sim::DriveParams p = test::rig_drive(node);
  p.encoder = EncoderKind::Incremental;
  // 19 / 20 look for a positive home switch (on above its edge), 21 / 22 for a negative one.
  p.rail.home = {true, kHome, method == 19 || method == 20};
  p.rail.limit_low = {true, kLow, false};
  p.rail.limit_high = {true, kHigh, true};
  p.rail.index_phase = kIndex;
  p.rail.hard_low = kHardLow;
  p.rail.hard_high = kHardHigh;
  return p;
}

enum class Behaviour { Normal, Instant, NoBit12, Bit13, NoSwitch, Fault, Signal };
const char* name(Behaviour b) {
  switch (b) {
    case Behaviour::Normal: return "normal";
    case Behaviour::Instant: return "instant completion";
    case Behaviour::NoBit12: return "bit 12 never set";
    case Behaviour::Bit13: return "bit 13 (homing error)";
    case Behaviour::NoSwitch: return "no switch";
    case Behaviour::Fault: return "fault mid-homing";
    case Behaviour::Signal: return "signal mid-homing";
  }
  return "?";
}

struct Result {
  bool attained = false, failed = false, restored = false;
  double seconds = 0;  // from the start (bit 4) to attained / failed
  std::uint64_t cycles = 0;
  Cia402State final_state = Cia402State::Unknown;
  std::string reason;
};

struct HomingRig {
  MasterConfig cfg;
  std::unique_ptr<Rig> rig;

  HomingRig(int method, double timeout = 30, double speed = 0) {
    cfg = rig_config(DriveMode::Csp);
    cfg.homing.timeout = timeout;
    if (speed > 0) {  // faster searches: keeps a table of many cases short
      cfg.homing.search_speed = speed;
      cfg.homing.zero_speed = speed / 4;
    }
    cfg.homing.jump_speed = 1.0;  // [m/s] a faster step is a lost count
    std::vector<sim::DriveParams> params;
    for (auto& a : cfg.axes) {
      a.encoder = EncoderKind::Incremental;
      a.homing_method = static_cast<std::int8_t>(method);
      a.homing_offset = 0.004;  // 0x607C: the home position reads d = home_offset + 4 mm
      params.push_back(homing_drive(a.node_id, method));
    }
    rig = std::make_unique<Rig>(cfg, params);
    for (int i = 0; i < 3; ++i) rig->drive(i).set_feedback(kStart, 0, 0);
    rig->bring_up();
  }

  // The master's sequence for every drive, as the lifecycle drives it: set
  // up (power off), enable, start, wait for the outcome, power off, mode back.
  // `mid` runs once, 100 ms after the start.
  template <class F>
  std::array<Result, 3> home(F&& mid, int max_cycles = 60000) {
    Rig& r = *rig;
    const can::Nanos t0 = r.hub.now();
    for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(r.master->begin_homing(i, t0));
    EXPECT_TRUE(r.master->homing_active());
    int started_at = -1;
    bool powered_off = false;
    for (int k = 0; k < max_cycles && r.master->homing_active(); ++k) {
      r.cycle();
      bool ready = true, over = true;
      for (int i = 0; i < 3; ++i) {
        const HomingPhase p = r.proxy(i).homing().phase;
        ready = ready && p == HomingPhase::Ready;
        over = over && (p == HomingPhase::Attained || p == HomingPhase::Failed || p == HomingPhase::Restoring ||
                        p == HomingPhase::Done);
      }
      if (ready && started_at < 0) {
        for (int i = 0; i < 3; ++i) {
          r.proxy(i).request_enable();
          r.master->start_homing(static_cast<std::size_t>(i));
        }
        started_at = k;
      }
      if (started_at >= 0 && k == started_at + 100) mid();
      if (over && !powered_off) {
        for (int i = 0; i < 3; ++i) r.proxy(i).request_disable_voltage();
        powered_off = true;
      }
    }
    EXPECT_FALSE(r.master->homing_active()) << "homing never ended";
    std::array<Result, 3> out;
    for (int i = 0; i < 3; ++i) {
      const HomingStatus& h = r.proxy(i).homing();
      out[static_cast<std::size_t>(i)] = {h.attained, h.failed, h.restored, (h.end_at - h.start_at).count() * 1e-9,
                                          h.end_cycle - h.start_cycle, r.drive(i).state(), h.reason};
    }
    return out;
  }
  std::array<Result, 3> home() {
    return home([] {});
  }
};

const int kMethods[] = {17, 18, 19, 20, 21, 22, 33, 34, 35, 37, -1, -2};

// One line of the table.
void print(int method, Behaviour b, const Result& r) {
  std::printf("| %3d | %-22s | %-8s | %8.3f s | %-20s | %s\n", method, name(b),
              r.attained ? "attained" : r.failed ? "failed" : "?", r.seconds, to_string(r.final_state),
              r.reason.substr(0, 110).c_str());
}

}  // namespace

// Every method homes each drive exactly where its rail's sensor is, the
// position then reads 0x607C there, and the drives end powered off in the
// run's mode, referenced.
TEST(Homing, EveryMethodFindsItsHomeAndTheCountReadsTheHomeOffset) {
  std::printf("| method | behaviour | outcome | time from start | final state | reason\n");
  for (const int m : kMethods) {
    HomingRig h(m);
    for (int i = 0; i < 3; ++i) {
      EXPECT_FALSE(h.rig->proxy(i).referenced()) << "method " << m;
      EXPECT_NE(std::string(h.rig->proxy(i).reference_note()).find("never homed"), std::string::npos);
    }
    const auto res = h.home();
    print(m, Behaviour::Normal, res[0]);
    for (int i = 0; i < 3; ++i) {
      const Result& r = res[static_cast<std::size_t>(i)];
      sim::SimDrive& d = h.rig->drive(i);
      const DriveProxy& p = h.rig->proxy(i);
      ASSERT_TRUE(r.attained) << "method " << m << ": " << r.reason;
      EXPECT_TRUE(r.restored) << "method " << m;
      EXPECT_TRUE(p.referenced()) << "method " << m;
      EXPECT_TRUE(d.homed());
      EXPECT_EQ(d.mode(), 8) << "the run's mode (CSP) back, method " << m;
      EXPECT_EQ(r.final_state, Cia402State::SwitchOnDisabled);
      // The sensor's position, latched exactly (a clean switch, the index) or,
      // for 35/37, where the motor stood.
      const double tol = m == 35 || m == 37 ? 1e-6 : 1e-9;
      EXPECT_NEAR(d.home_angle(), expected_home(m), tol) << "method " << m;
      // The position now reads 0x607C at the home angle: d = home_offset + homing_offset there.
      const AxisConfig& a = h.cfg.axes[static_cast<std::size_t>(i)];
      const double rpc = kTwoPi / a.counts_per_rev;
      const double counts_home = a.polarity * a.homing_offset * p.scaling().counts_per_metre();
      const double expect = std::round(counts_home) + (d.angle() - d.home_angle()) / rpc;
      EXPECT_NEAR(d.position_counts(), expect, 1.0) << "method " << m << " axis " << i;
      const double d_true = a.home_offset + a.homing_offset + a.polarity * a.pulley_radius * (d.angle() - d.home_angle());
      EXPECT_NEAR(p.feedback().position, d_true, 2.0 / p.scaling().counts_per_metre()) << "method " << m;
      EXPECT_TRUE(p.healthy()) << p.reason();
      // A moving method takes its time; 35/37 complete within a few cycles of the start.
      if (m == 35 || m == 37) {
        EXPECT_LE(r.cycles, 3u) << "method " << m;
      } else {
        EXPECT_GT(r.seconds, 0.05) << "method " << m;
      }
    }
  }
}

// Each way a drive's homing goes wrong, per method: the master ends it with
// the drive named and the bits it saw, never hangs, and gives the run's mode back.
TEST(Homing, EveryFailureEndsNamedAndGivesTheModeBack) {
  std::printf("| method | behaviour | outcome | time from start | final state | reason\n");
  const Behaviour kinds[] = {Behaviour::Instant, Behaviour::NoBit12, Behaviour::Bit13, Behaviour::NoSwitch,
                             Behaviour::Fault, Behaviour::Signal};
  for (const int m : kMethods) {
    for (const Behaviour b : kinds) {
      const bool switch_method = m >= 17 && m <= 22;
      if (b == Behaviour::NoSwitch && !switch_method) continue;  // only switch methods look for one
      HomingRig h(m, /*timeout=*/5.0, /*speed=*/0.2);
      sim::SimDrive& d = h.rig->drive(1);  // node 2 misbehaves, 1 and 3 home normally
      if (b == Behaviour::Instant) d.set_homing_instant(true);
      if (b == Behaviour::NoBit12) d.set_homing_no_bit12(true);
      if (b == Behaviour::Bit13) d.set_homing_error_after(0.05);
      if (b == Behaviour::NoSwitch) d.set_homing_no_switch(true);
      const auto res = h.home([&] {
        if (b == Behaviour::Fault) d.inject_fault(0x2310);  // over-current, mid-search
        if (b == Behaviour::Signal) h.rig->master->abort_homing("stopped by the operator (SIGINT)");
      });
      const Result& r = res[1];
      print(m, b, r);
      EXPECT_TRUE(res[0].attained || b == Behaviour::Signal) << "method " << m << " " << name(b) << ": " << res[0].reason;
      EXPECT_EQ(res[0].restored, true);
      const std::string why = r.reason;
      if ((m == 35 || m == 37) && b != Behaviour::NoBit12) {  // complete at once: over before anything else happens
        EXPECT_TRUE(r.attained) << name(b) << " method " << m << ": " << why;
        continue;
      }
      switch (b) {
        case Behaviour::Instant:  // completes in the cycle it starts: seen at once, not missed
          EXPECT_TRUE(r.attained) << name(b) << " method " << m << ": " << why;
          EXPECT_LE(r.cycles, 3u);
          EXPECT_TRUE(h.rig->proxy(1).referenced());
          break;
        case Behaviour::NoBit12:
          EXPECT_TRUE(r.failed);
          EXPECT_NE(why.find("node 2: homing not attained within 5 s"), std::string::npos) << why;
          EXPECT_NE(why.find("bit 12 (homing attained) never"), std::string::npos) << why;
          EXPECT_NEAR(r.seconds, 5.0, 0.01);
          break;
        case Behaviour::Bit13:
          EXPECT_TRUE(r.failed);
          EXPECT_NE(why.find("node 2: homing error (statusword bit 13"), std::string::npos) << why;
          break;
        case Behaviour::NoSwitch:  // the search runs into the hard stop: the drive's homing error
          EXPECT_TRUE(r.failed);
          EXPECT_NE(why.find("node 2: homing error"), std::string::npos) << why;
          break;
        case Behaviour::Fault:
          EXPECT_TRUE(r.failed);
          EXPECT_NE(why.find("node 2: the drive went to Fault during homing"), std::string::npos) << why;
          EXPECT_EQ(r.final_state, Cia402State::Fault);
          break;
        case Behaviour::Signal:
          EXPECT_TRUE(r.failed);
          EXPECT_NE(why.find("node 2: stopped by the operator"), std::string::npos) << why;
          break;
        case Behaviour::Normal: break;
      }
      if (r.failed) {
        EXPECT_FALSE(h.rig->proxy(1).referenced()) << name(b) << " method " << m;
      }
      // The run's mode is back on every drive but one left in Fault (its mode changes after the reset).
      if (b != Behaviour::Fault) {
        EXPECT_TRUE(r.restored) << name(b) << " method " << m << ": " << why;
        EXPECT_EQ(d.mode(), 8) << name(b) << " method " << m;
      }
    }
  }
}

// The edge is a real one: the controlword before the start has bit 4 clear,
// the start has it set, and it falls again once the homing is over.
TEST(Homing, BitFourRisesOnceAndFallsAfterwards) {
  HomingRig h(21);
  Rig& r = *h.rig;
  for (std::size_t i = 0; i < 3; ++i) ASSERT_TRUE(r.master->begin_homing(i, r.hub.now()));
  EXPECT_FALSE(r.master->begin_homing(0, r.hub.now())) << "a second begin while one runs";
  int rises = 0, falls = 0;
  std::uint16_t last = 0;
  bool started = false;
  for (int k = 0; k < 20000 && r.master->homing_active(); ++k) {
    r.cycle();
    const std::uint16_t cw = r.proxy(0).controlword();
    if ((cw & cw::homing_start) && !(last & cw::homing_start)) {
      ++rises;
      EXPECT_EQ(last, cw::enable_operation) << "the edge follows an Enable operation with bit 4 clear";
    }
    if (!(cw & cw::homing_start) && (last & cw::homing_start)) ++falls;
    last = cw;
    if (!started && r.proxy(0).homing().phase == HomingPhase::Ready && r.proxy(1).homing().phase == HomingPhase::Ready &&
        r.proxy(2).homing().phase == HomingPhase::Ready) {
      for (int i = 0; i < 3; ++i) {
        r.proxy(i).request_enable();
        r.master->start_homing(static_cast<std::size_t>(i));
      }
      started = true;
    }
    if (r.proxy(0).homing().phase == HomingPhase::Attained)
      for (int i = 0; i < 3; ++i) r.proxy(i).request_disable_voltage();
  }
  EXPECT_EQ(rises, 1);
  EXPECT_EQ(falls, 1);
  EXPECT_TRUE(r.proxy(0).homing().attained);
}

// A reference is lost, and said so, by a reboot (boot-up frame), a power
// stage that loses its supply, an encoder EMCY, and a position jump.
TEST(Homing, TheReferenceIsLostAndSaidSo) {
  for (int what = 0; what < 4; ++what) {
    HomingRig h(35);
    const auto res = h.home();
    ASSERT_TRUE(res[2].attained);
    Rig& r = *h.rig;
    ASSERT_TRUE(r.proxy(2).referenced());
    r.proxy(2).request_enable();
    for (int k = 0; k < 20; ++k) r.cycle();
    const char* expect = "";
    switch (what) {
      case 0:
        r.drive(2).reboot(r.hub.now());
        expect = "the drive rebooted (boot-up)";
        break;
      case 1:
        r.drive(2).set_power_stage(false);
        expect = "voltage";  // the EMCY 0x3220 (DC link under-voltage) or statusword bit 4, whichever comes first
        break;
      case 2:
        r.drive(2).inject_fault(0x7305);  // incremental sensor 1 faulty
        expect = "EMCY 0x7305";
        break;
      case 3:
        r.drive(2).set_feedback(r.drive(2).angle() + 2.0, 0, 0);  // 40 mm in one period: a lost count
        expect = "jumped";
        break;
    }
    for (int k = 0; k < 1500; ++k) r.cycle();  // the strict drive boots in 1 s
    EXPECT_FALSE(r.proxy(2).referenced()) << "case " << what;
    EXPECT_NE(std::string(r.proxy(2).reference_note()).find(expect), std::string::npos)
        << "case " << what << ": " << r.proxy(2).reference_note();
    EXPECT_TRUE(r.proxy(2).health().reference_lost) << "case " << what;
    EXPECT_NE(std::string(r.proxy(2).reason()).find("node 3"), std::string::npos) << r.proxy(2).reason();
    if (what == 0) {  // silent first (no TPDO within 3 cycles), then the boot-up says why: the lost reference is the reason
      EXPECT_STREQ(r.proxy(2).reason(), "node 3 reference lost: the drive rebooted (boot-up): home again");
    }
    EXPECT_TRUE(r.proxy(0).referenced()) << "the others keep theirs";
  }
}

// Bring-up sends reset communication: a drive homed by an earlier run keeps
// its reference and the master finds it (bit 12 in mode 6); reset node, when
// configured, makes an incremental drive lose it.
TEST(Homing, ABringUpKeepsAReferenceUnlessToldToResetTheNode) {
  for (const NmtReset reset : {NmtReset::Communication, NmtReset::Node}) {
    HomingRig h(21);
    const auto res = h.home();
    ASSERT_TRUE(res[0].attained);
    Rig& r = *h.rig;
    const std::int32_t counts = r.drive(0).position_counts();
    ASSERT_TRUE(r.master->release().ok());
    MasterConfig cfg = h.cfg;
    cfg.bus.reset = reset;
    r.master = std::make_unique<Master>(r.master_ep, cfg);
    r.bring_up();
    for (int i = 0; i < 3; ++i) {
      if (reset == NmtReset::Communication) {
        EXPECT_TRUE(r.proxy(i).referenced()) << "axis " << i;
        EXPECT_TRUE(r.drive(i).homed());
      } else {
        EXPECT_FALSE(r.proxy(i).referenced()) << "axis " << i;
        EXPECT_NE(std::string(r.proxy(i).reference_note()).find("never homed"), std::string::npos);
      }
      EXPECT_EQ(r.drive(i).mode(), 8);
    }
    if (reset == NmtReset::Communication) {
      EXPECT_EQ(r.drive(0).position_counts(), counts);
    }
  }
}

// lindelta_simdrives --faults: the homing entries of a fault script make
// node 2's homing fail (the others home), each as the master reports it.
TEST(Homing, FaultScriptEntriesMakeTheHomingFail) {
  const std::pair<sim::ScriptedFaultKind, const char*> kinds[] = {
      {sim::ScriptedFaultKind::HomingNoSwitch, "homing error"},
      {sim::ScriptedFaultKind::HomingNoBit12, "homing not attained within 5 s"},
      {sim::ScriptedFaultKind::HomingError, "homing error (statusword bit 13"}};
  for (const auto& [kind, expect] : kinds) {
    HomingRig h(21, 5.0, 0.2);
    sim::SimDrive* drives[] = {&h.rig->drive(0), &h.rig->drive(1), &h.rig->drive(2)};
    sim::ScriptedFault f;
    f.kind = kind;
    f.node = 2;
    f.at = 0;
    sim::FaultSchedule script({f}, drives);
    script.tick(0, h.rig->hub.now(), [](const std::string&) {});
    const auto res = h.home();
    EXPECT_TRUE(res[0].attained && res[2].attained) << to_string(kind);
    EXPECT_TRUE(res[1].failed) << to_string(kind);
    EXPECT_NE(res[1].reason.find(std::string("node 2: ") + expect), std::string::npos) << res[1].reason;
  }
}

// A bouncing switch (chatter within 0.01 rad of its edge): still one homing
// per drive, the home where the first chatter was read, within the bounce.
TEST(Homing, ABouncingSwitchHomesWithinTheBounce) {
  for (const int m : {19, 21, 22}) {
    auto cfg = rig_config(DriveMode::Csp);
    std::vector<sim::DriveParams> params;
    for (auto& a : cfg.axes) {
      a.encoder = EncoderKind::Incremental;
      a.homing_method = static_cast<std::int8_t>(m);
      sim::DriveParams p = homing_drive(a.node_id, m);
      p.rail.bounce = 0.01;
      params.push_back(p);
    }
    HomingRig h(m);
    h.cfg = cfg;
    h.rig = std::make_unique<Rig>(cfg, params);
    for (int i = 0; i < 3; ++i) h.rig->drive(i).set_feedback(kStart, 0, 0);
    h.rig->bring_up();
    const auto res = h.home();
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(res[static_cast<std::size_t>(i)].attained) << "method " << m << ": " << res[static_cast<std::size_t>(i)].reason;
      EXPECT_NEAR(h.rig->drive(i).home_angle(), kHome, 0.01) << "method " << m;
      EXPECT_NE(h.rig->drive(i).home_angle(), kHome) << "a bouncing switch is not latched at its exact edge";
    }
  }
}
