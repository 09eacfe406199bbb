// A master and a DriveBank on the in-process bus: the set-up the simulated robot uses.
#include <gtest/gtest.h>

#include "lindelta/canopen/master.hpp"
#include "lindelta/sim/drive_bank.hpp"

using namespace lindelta;

TEST(DriveBank, BringsUpAgainstTheMasterFromItsAxisConfig) {
  canopen::MasterConfig c;
  c.axes.resize(3);
  Robot robot;
  for (int i = 0; i < 3; ++i) {
    c.axes[i] = {.node_id = i + 4, .counts_per_rev = 65536, .pulley_radius = 0.015, .polarity = 1, .home_offset = 0.0,
                 .rated_torque = 0.64, .max_torque = 1.9};
    robot.drive[i].r = 0.015;
    robot.drive[i].J_m = 1.2e-4;
  }
  can::InProcBus hub;
  auto& ep = hub.endpoint("master");
  sim::DriveBank bank(hub, sim::drive_params(c.axes, robot));
  ASSERT_EQ(bank.size(), 3u);
  EXPECT_EQ(bank[1].node(), 5);
  bank.power_on();
  canopen::Master m(ep, c);
  ASSERT_NO_THROW(m.configure());
  ASSERT_NO_THROW(m.start());
  for (std::size_t i = 0; i < 3; ++i) m.drive(i).request_enable();
  for (int k = 0; k < 10; ++k) {
    m.read(hub.now());
    m.write(hub.now());
    bank.process(hub.now());
    bank.step_motors(1e-3);
    hub.advance(std::chrono::milliseconds(1));
  }
  EXPECT_TRUE(m.all_enabled()) << m.reason();
  EXPECT_DOUBLE_EQ(m.drive(2).scaling().rated_torque, 0.64);
  std::uint32_t v = 0;
  ASSERT_EQ(bank[0].read(0x6072, 0, v), 0u);
  EXPECT_EQ(v, 2969u);  // 1.9 / 0.64 N·m in per mille
}

// The config's sim.drive profiles reach the drives, axis by axis.
TEST(DriveBank, DrivesTakeTheirProfiles) {
  std::array<canopen::AxisConfig, 3> axes{};
  Robot robot;
  for (int i = 0; i < 3; ++i) {
    axes[i].node_id = i + 1;
    robot.drive[i].J_m = 1e-4;
  }
  std::array<sim::DriveProfile, 3> profiles = {sim::DriveProfile::strict(), sim::DriveProfile::lenient(),
                                               sim::DriveProfile::strict()};
  profiles[2].sdo_latency = 0.02;
  const auto p = sim::drive_params(axes, robot, profiles);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].profile.boot_time, sim::DriveProfile::strict().boot_time);
  EXPECT_FALSE(p[1].profile.sync_loss);
  EXPECT_EQ(p[2].profile.sdo_latency, 0.02);
  for (const auto& q : sim::drive_params(axes, robot)) EXPECT_FALSE(q.profile.sync_loss);  // none given: lenient
  can::InProcBus hub;
  sim::DriveBank bank(hub, p);
  EXPECT_EQ(bank[2].params().profile.sdo_latency, 0.02);
}
