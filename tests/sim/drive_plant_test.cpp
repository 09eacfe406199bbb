// Coupling a simulated drive to an external plant through torque(dt) and
// set_feedback(), the way the robot plant drives three of them.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "lindelta/can/inproc_bus.hpp"
#include "lindelta/canopen/pdo.hpp"
#include "lindelta/sim/drive.hpp"

using namespace lindelta;
using namespace lindelta::canopen;
using namespace std::chrono_literals;

TEST(SimDrivePlant, CspLoopClosesThroughAnExternalPlant) {
  can::InProcBus hub;
  auto& m = hub.endpoint("master");
  auto& e = hub.endpoint("drive");
  sim::DriveParams p;
  p.node = 2;
  p.inertia = 5e-4;  // the loop gains assume the plant's reflected inertia
  p.profile = sim::DriveProfile::lenient();
  sim::SimDrive d(e, p);
  d.power_on(hub.now());
  d.tick(hub.now() + 30ms);
  // Map RPDO1 = CSP mapping, start, enable (by SDO-equivalent object writes).
  ASSERT_EQ(d.write(0x1400, 1, 0x80000202), 0u);
  ASSERT_EQ(d.write(0x1400, 2, 1), 0u);
  ASSERT_EQ(d.write(0x1600, 0, 0), 0u);
  const PdoMapping rp = default_rpdo(DriveMode::Csp);
  for (int i = 0; i < rp.count; ++i) ASSERT_EQ(d.write(0x1600, static_cast<std::uint8_t>(i + 1), rp.entry[i].encoded()), 0u);
  ASSERT_EQ(d.write(0x1600, 0, rp.count), 0u);
  ASSERT_EQ(d.write(0x1400, 1, 0x202), 0u);
  ASSERT_EQ(d.write(0x6060, 0, 8), 0u);
  m.send(can::make_frame(0, 2, {1, 2}));
  d.process(hub.now());
  for (std::uint16_t c : {0x06, 0x07, 0x0F}) ASSERT_EQ(d.write(0x6040, 0, c), 0u);
  ASSERT_EQ(d.state(), Cia402State::OperationEnabled);

  // The plant: inertia 5e-4 with gravity-like constant load -0.3 N·m, 10 substeps per cycle.
  double th = 0, w = 0;
  const double h = 1e-4;
  const double goal = 2.0;  // rad
  for (int k = 0; k < 1500; ++k) {
    const double target = goal * std::min(1.0, k / 500.0);
    can::Frame r = can::make_frame(0x202, 8);
    put_le(&r.data[0], 0x0F, 2);
    put_le(&r.data[2], static_cast<std::uint32_t>(static_cast<std::int32_t>(target / (2 * std::numbers::pi) * 131072)), 4);
    put_le(&r.data[6], static_cast<std::uint16_t>(static_cast<std::int16_t>(std::lround(0.3 / 1.27 * 1000))), 2);
    m.send(r);
    m.send(can::make_frame(0x080, 0));
    d.process(hub.now());
    for (int s = 0; s < 10; ++s) {
      const double tau = d.torque(h);
      w += (tau - 0.3) / 5e-4 * h;
      th += w * h;
      d.set_feedback(th, w, tau);
    }
    hub.advance(1ms);
  }
  // The torque offset carries the load, the loop holds the goal: the drive reports the plant's angle.
  EXPECT_NEAR(th, goal, 2e-3);
  EXPECT_NEAR(d.applied_torque(), 0.3, 0.01);
  EXPECT_EQ(d.position_counts(), static_cast<std::int32_t>(std::lround(th / (2 * std::numbers::pi) * 131072)));
  std::uint32_t v = 0;
  ASSERT_EQ(d.read(0x6077, 0, v), 0u);
  EXPECT_NEAR(static_cast<std::int16_t>(v), 0.3 / 1.27 * 1000, 8);
}
