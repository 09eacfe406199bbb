#include <gtest/gtest.h>

#include "lindelta/can/inproc_bus.hpp"
#include "lindelta/canopen/cia402.hpp"
#include "lindelta/sim/drive.hpp"

using namespace lindelta;
using namespace lindelta::canopen;

TEST(Cia402, DecodesTheStatuswordTable) {
  struct Case { std::uint16_t sw; Cia402State s; };
  const Case cases[] = {
      {0x0000, Cia402State::NotReadyToSwitchOn}, {0x0040, Cia402State::SwitchOnDisabled},
      {0x0250, Cia402State::SwitchOnDisabled},   {0x0021, Cia402State::ReadyToSwitchOn},
      {0x0231, Cia402State::ReadyToSwitchOn},    {0x0023, Cia402State::SwitchedOn},
      {0x0027, Cia402State::OperationEnabled},   {0x1237, Cia402State::OperationEnabled},
      {0x0007, Cia402State::QuickStopActive},    {0x000F, Cia402State::FaultReactionActive},
      {0x0008, Cia402State::Fault},              {0x0218, Cia402State::Fault},
      {0x0001, Cia402State::Unknown},            {0x0061, Cia402State::Unknown},
  };
  for (const auto& c : cases) EXPECT_EQ(decode_state(c.sw), c.s) << std::hex << c.sw;
}

TEST(Cia402, ControlwordsWalkOneStepTowardTheGoal) {
  using S = Cia402State;
  EXPECT_EQ(next_controlword(S::SwitchOnDisabled, Cia402Goal::Enabled), 0x06);
  EXPECT_EQ(next_controlword(S::ReadyToSwitchOn, Cia402Goal::Enabled), 0x07);
  EXPECT_EQ(next_controlword(S::SwitchedOn, Cia402Goal::Enabled), 0x0F);
  EXPECT_EQ(next_controlword(S::OperationEnabled, Cia402Goal::Enabled), 0x0F);
  EXPECT_EQ(next_controlword(S::OperationEnabled, Cia402Goal::Disabled), 0x06);
  EXPECT_EQ(next_controlword(S::OperationEnabled, Cia402Goal::QuickStop), 0x02);
  EXPECT_EQ(next_controlword(S::QuickStopActive, Cia402Goal::Enabled), 0x00);
  EXPECT_EQ(next_controlword(S::Fault, Cia402Goal::Enabled), 0x00);
  EXPECT_EQ(next_controlword(S::FaultReactionActive, Cia402Goal::Enabled), 0x00);
}

// The master's controlwords against the simulated drive's state machine, one step a cycle.
TEST(Cia402, EnablesASimulatedDriveInThreeSteps) {
  can::InProcBus hub;
  auto& ep = hub.endpoint("drive");
  sim::SimDrive d(ep, sim::DriveParams{});
  d.power_on(hub.now());
  hub.advance(std::chrono::milliseconds(50));
  d.tick(hub.now());
  ASSERT_EQ(d.state(), Cia402State::SwitchOnDisabled);
  ASSERT_EQ(d.write(0x6060, 0, 8), 0u);
  int steps = 0;
  while (decode_state(d.statusword()) != Cia402State::OperationEnabled && steps < 10) {
    ASSERT_EQ(d.write(0x6040, 0, next_controlword(decode_state(d.statusword()), Cia402Goal::Enabled)), 0u);
    ++steps;
  }
  EXPECT_EQ(steps, 3);
  EXPECT_TRUE(d.statusword() & sw::following);
  ASSERT_EQ(d.write(0x6040, 0, next_controlword(d.state(), Cia402Goal::QuickStop)), 0u);
  EXPECT_EQ(d.state(), Cia402State::QuickStopActive);
  d.tick(hub.now());  // the motor stands still: quick stop ends in switch on disabled (option 2)
  EXPECT_EQ(d.state(), Cia402State::SwitchOnDisabled);
}
