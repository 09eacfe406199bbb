// The integration scenario, written once against can::Bus so it runs on the
// in-process bus (host, every build) and on a real kernel vcan0 (label vcan):
// configure and enable three simulated drives, run N SYNC cycles in CSP or
// CST, and check every cycle's RPDOs, SYNC and TPDOs as a sniffer on the same
// bus saw them, and the master's decoded feedback against the TPDO bytes.
#pragma once
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <thread>

#include "../canopen/rig.hpp"
#include "lindelta/canopen/master.hpp"
#include "lindelta/canopen/pdo.hpp"

namespace lindelta::test {

using canopen::DriveMode;

class Env {
 public:
  virtual ~Env() = default;
  virtual can::Bus& master_bus() = 0;
  virtual can::Bus& sniffer() = 0;
  virtual can::Nanos now() = 0;
  virtual void after_write() = 0;   // let the drives answer this cycle's SYNC
  virtual void pace(can::Nanos) {}  // wait for the cycle's absolute start time
  virtual canopen::MasterConfig config(DriveMode mode) { return rig_config(mode); }
};

struct Seen {
  bool tpdo = false;
  std::uint16_t statusword = 0;
  std::int32_t position = 0;
  std::int16_t torque = 0;
};

// Reads the sniffer until this cycle's three TPDOs are in (or 2 s pass).
inline void check_cycle(Env& env, canopen::Master& m, int cycle, std::array<Seen, 3>& seen) {
  using namespace canopen;
  int rpdos = 0, tpdos = 0;
  bool sync = false;
  can::Frame f;
  const can::Nanos deadline = env.sniffer().now() + std::chrono::seconds(2);
  seen = {};
  while (tpdos < 3) {
    const can::Nanos left = deadline - env.sniffer().now();
    if (left.count() <= 0 || env.sniffer().receive(f, left) != can::RecvStatus::Ok) {
      ADD_FAILURE() << "cycle " << cycle << ": only " << tpdos << " TPDOs after SYNC within 2 s";
      return;
    }
    if (f.timestamp.count() == 0) ADD_FAILURE() << "cycle " << cycle << ": frame without a receive timestamp";
    const CobInfo c = classify(f.id);
    if (c.function == Function::Heartbeat) continue;
    if (c.function == Function::Rpdo1 && c.node >= 1 && c.node <= 3) {
      EXPECT_FALSE(sync) << "cycle " << cycle << ": RPDO after SYNC";
      const DriveProxy& p = m.drive(c.node - 1u);
      EXPECT_EQ(get_le(&f.data[0], 2), p.controlword()) << "cycle " << cycle;
      if (p.mode() == DriveMode::Csp) {
        EXPECT_EQ(f.len, 8);
        EXPECT_EQ(static_cast<std::int32_t>(get_le(&f.data[2], 4)), p.target_counts()) << "cycle " << cycle;
        EXPECT_EQ(static_cast<std::int16_t>(get_le(&f.data[6], 2)), p.torque_permille()) << "cycle " << cycle;
      } else {
        EXPECT_EQ(f.len, 4);
        EXPECT_EQ(static_cast<std::int16_t>(get_le(&f.data[2], 2)), p.torque_permille()) << "cycle " << cycle;
      }
      ++rpdos;
    } else if (c.function == Function::Sync) {
      EXPECT_EQ(f.len, 0);
      EXPECT_EQ(rpdos, 3) << "cycle " << cycle << ": SYNC before all RPDOs";
      sync = true;
    } else if (c.function == Function::Tpdo1 && c.node >= 1 && c.node <= 3) {
      EXPECT_TRUE(sync) << "cycle " << cycle << ": TPDO before SYNC";
      EXPECT_EQ(f.len, 8);
      Seen& s = seen[c.node - 1u];
      EXPECT_FALSE(s.tpdo) << "cycle " << cycle << ": two TPDOs from node " << int(c.node);
      s = {true, static_cast<std::uint16_t>(get_le(&f.data[0], 2)), static_cast<std::int32_t>(get_le(&f.data[2], 4)),
           static_cast<std::int16_t>(get_le(&f.data[6], 2))};
      ++tpdos;
    } else {
      ADD_FAILURE() << "cycle " << cycle << ": unexpected frame 0x" << std::hex << f.id;
    }
  }
}

inline void run_scenario(Env& env, DriveMode mode, int cycles) {
  using namespace canopen;
  Master m(env.master_bus(), env.config(mode));
  ASSERT_NO_THROW(m.configure());
  ASSERT_NO_THROW(m.start());
  can::Frame f;
  while (env.sniffer().poll(f) == can::RecvStatus::Ok) {}
  const can::Nanos period{1'000'000};
  const can::Nanos t0 = env.now();
  std::array<Seen, 3> seen{};
  auto cycle = [&](int k, auto&& setpoints) {
    env.pace(t0 + k * period);
    m.read(env.now());
    setpoints();
    m.write(env.now());
    env.after_write();
    check_cycle(env, m, k, seen);
  };
  for (std::size_t i = 0; i < 3; ++i) m.drive(i).request_enable();
  int k = 0;
  for (; k < 50; ++k) {
    bool all = true;
    for (std::size_t i = 0; i < 3; ++i) all = all && m.drive(i).enabled();
    if (all) break;
    cycle(k, [] {});
  }
  ASSERT_LT(k, 50) << "drives not enabled: " << m.reason();
  EXPECT_LE(k, 5);
  std::array<double, 3> start{};
  for (std::size_t i = 0; i < 3; ++i) start[i] = m.drive(i).feedback().position;
  for (int n = 0; n < cycles; ++n, ++k) {
    const double t = n * 1e-3;
    cycle(k, [&] {
      for (std::size_t i = 0; i < 3; ++i) {
        DriveProxy& p = m.drive(i);
        // Feedback: exactly what the drive sent after the previous SYNC.
        ASSERT_TRUE(p.feedback().fresh) << "cycle " << k;
        ASSERT_TRUE(seen[i].tpdo);
        EXPECT_EQ(p.feedback().statusword, seen[i].statusword) << "cycle " << k;
        EXPECT_EQ(p.feedback().position_counts, seen[i].position) << "cycle " << k;
        EXPECT_EQ(p.feedback().torque_permille, seen[i].torque) << "cycle " << k;
        EXPECT_NEAR(p.feedback().position, p.scaling().to_metres(seen[i].position), 1e-12);
        EXPECT_NEAR(p.feedback().torque, p.scaling().to_nm(seen[i].torque), 1e-12);
        EXPECT_TRUE(p.enabled()) << "cycle " << k << ": " << p.reason();
        if (mode == DriveMode::Csp)
          EXPECT_TRUE(p.set_position(start[i] + 0.005 * std::sin(2 * std::numbers::pi * t), 0.02));
        else
          EXPECT_TRUE(p.set_torque(0.1 * std::sin(2 * std::numbers::pi * 2 * t)));
      }
    });
    if (::testing::Test::HasFatalFailure()) return;
  }
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(m.drive(i).healthy()) << m.drive(i).reason();
  EXPECT_EQ(m.stats().unexpected, 0u);
  EXPECT_EQ(m.stats().malformed, 0u);
  EXPECT_EQ(m.stats().tx_full, 0u);
  EXPECT_EQ(m.stats().cycles, static_cast<std::uint64_t>(k));
  EXPECT_TRUE(m.release().ok());
}

}  // namespace lindelta::test
