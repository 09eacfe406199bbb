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

// Every state × every goal, written out: the controlword the master sends.
TEST(Cia402, ControlwordForEveryStateAndGoal) {
  using S = Cia402State;
  using G = Cia402Goal;
  constexpr G goals[] = {G::Shutdown, G::Enabled, G::QuickStop, G::DisableVoltage};
  const struct { S s; std::uint16_t cw[4]; } table[] = {
      //                         Shutdown Enabled QuickStop DisableVoltage
      {S::NotReadyToSwitchOn,   {0x00,    0x00,   0x00,     0x00}},
      {S::SwitchOnDisabled,     {0x06,    0x06,   0x00,     0x00}},
      {S::ReadyToSwitchOn,      {0x06,    0x07,   0x02,     0x00}},
      {S::SwitchedOn,           {0x06,    0x0F,   0x02,     0x00}},
      {S::OperationEnabled,     {0x06,    0x0F,   0x02,     0x00}},
      {S::QuickStopActive,      {0x00,    0x00,   0x02,     0x00}},
      {S::FaultReactionActive,  {0x00,    0x00,   0x00,     0x00}},
      {S::Fault,                {0x00,    0x00,   0x00,     0x00}},
      {S::Unknown,              {0x00,    0x00,   0x00,     0x00}},
  };
  for (const auto& row : table)
    for (int g = 0; g < 4; ++g)
      EXPECT_EQ(next_controlword(row.s, goals[g]), row.cw[g]) << to_string(row.s) << " -> " << to_string(goals[g]);
}

// The same through the device's end of the encoding (device_transition): from
// every state, the controlwords for a goal reach the goal's state within three
// steps and stay there; a drive in Fault never leaves it and no controlword for
// any goal ever carries bit 7; Quick stop active is never left back to
// Operation enabled (transition 16) even where the option code allows it.
TEST(Cia402, EveryGoalReachesItsStateAndNoneLeavesFault) {
  using S = Cia402State;
  using G = Cia402Goal;
  const S states[] = {S::SwitchOnDisabled, S::ReadyToSwitchOn, S::SwitchedOn, S::OperationEnabled,
                      S::QuickStopActive,  S::FaultReactionActive, S::Fault};
  const struct { G g; S from_enabled; S otherwise; } goals[] = {
      {G::Shutdown, S::ReadyToSwitchOn, S::ReadyToSwitchOn},
      {G::Enabled, S::OperationEnabled, S::OperationEnabled},
      {G::QuickStop, S::QuickStopActive, S::SwitchOnDisabled},
      {G::DisableVoltage, S::SwitchOnDisabled, S::SwitchOnDisabled},
  };
  for (bool may_reenable : {false, true}) {
    for (const auto& goal : goals) {
      for (const S start : states) {
        S s = start;
        std::uint16_t previous = 0;
        for (int step = 0; step < 6; ++step) {
          const std::uint16_t c = next_controlword(s, goal.g);
          EXPECT_EQ(c & cw::fault_reset, 0) << to_string(start) << " -> " << to_string(goal.g);
          const S next = device_transition(s, decode_controlword(c, previous), may_reenable).to;
          if (s == S::QuickStopActive) {
            EXPECT_NE(next, S::OperationEnabled) << to_string(goal.g);
          }
          previous = c;
          s = next;
        }
        if (start == S::Fault || start == S::FaultReactionActive) {
          EXPECT_EQ(s, start) << to_string(goal.g);  // the fault reaction ends on the device's side only
          continue;
        }
        const S want = start == S::OperationEnabled || start == S::QuickStopActive ? goal.from_enabled : goal.otherwise;
        EXPECT_EQ(s, want) << to_string(start) << " -> " << to_string(goal.g);
      }
    }
  }
}

// The device's end of the encoding: every state's statusword decodes to it,
// with or without the bits the device adds (voltage enabled, warning, remote,
// target reached, the mode bits 12 and 13).
TEST(Cia402, StatuswordOfEveryStateDecodesToIt) {
  using S = Cia402State;
  const struct { S s; std::uint16_t value; } table[] = {
      {S::NotReadyToSwitchOn, 0x0020}, {S::SwitchOnDisabled, 0x0060}, {S::ReadyToSwitchOn, 0x0021},
      {S::SwitchedOn, 0x0023},         {S::OperationEnabled, 0x0027}, {S::QuickStopActive, 0x0007},
      {S::FaultReactionActive, 0x002F}, {S::Fault, 0x0028},
  };
  for (const auto& c : table) {
    EXPECT_EQ(statusword_of(c.s), c.value) << to_string(c.s);
    for (std::uint16_t extra : {0x0000, 0x0010, 0x0090, 0x3610, 0xFF90})
      EXPECT_EQ(decode_state(static_cast<std::uint16_t>(statusword_of(c.s) | extra)), c.s)
          << to_string(c.s) << " + " << std::hex << extra;
  }
  EXPECT_EQ(statusword_of(S::Unknown), 0u);
}

// The master's cw:: codes are the commands the device decodes; bit 7 counts
// only on its rising edge, and Disable voltage / Quick stop are honoured with
// bit 7 held high.
TEST(Cia402, ControlwordsDecodeToTheirCommands) {
  using C = Cia402Command;
  EXPECT_EQ(decode_controlword(cw::shutdown, 0), C::Shutdown);
  EXPECT_EQ(decode_controlword(cw::switch_on, 0), C::SwitchOn);
  EXPECT_EQ(decode_controlword(cw::disable_operation, 0x0F), C::SwitchOn);  // same code
  EXPECT_EQ(decode_controlword(cw::enable_operation, 0), C::EnableOperation);
  EXPECT_EQ(decode_controlword(cw::disable_voltage, 0), C::DisableVoltage);
  EXPECT_EQ(decode_controlword(cw::quick_stop, 0), C::QuickStop);
  EXPECT_EQ(decode_controlword(cw::fault_reset, 0), C::FaultReset);
  EXPECT_EQ(decode_controlword(cw::fault_reset, cw::fault_reset), C::DisableVoltage);  // held: no edge
  EXPECT_EQ(decode_controlword(0x008F, 0x0000), C::FaultReset);
  EXPECT_EQ(decode_controlword(0x008F, 0x0080), C::None);   // enable needs bit 7 clear
  EXPECT_EQ(decode_controlword(0x0086, 0x0080), C::None);   // so does shutdown
  EXPECT_EQ(decode_controlword(0x0082, 0x0080), C::QuickStop);
  EXPECT_EQ(decode_controlword(0x000B, 0), C::QuickStop);   // x01x
  EXPECT_EQ(decode_controlword(0x000E, 0), C::Shutdown);    // x110
  EXPECT_EQ(decode_controlword(0x000D, 0), C::DisableVoltage);  // xx0x
  EXPECT_EQ(decode_controlword(0x010F, 0), C::EnableOperation);  // halt is not a command
}

// One row per CiA 402 transition (Figure "state machine", numbers as there):
// from, controlword, to, transitions taken.
TEST(Cia402, EveryDeviceTransition) {
  using S = Cia402State;
  struct Row {
    int number;
    S from;
    std::uint16_t controlword, previous;
    bool reenable;
    S to;
    std::uint8_t first, second;
  };
  const Row rows[] = {
      {2, S::SwitchOnDisabled, cw::shutdown, 0, false, S::ReadyToSwitchOn, 2, 0},
      {3, S::ReadyToSwitchOn, cw::switch_on, 0, false, S::SwitchedOn, 3, 0},
      {34, S::ReadyToSwitchOn, cw::enable_operation, 0, false, S::OperationEnabled, 3, 4},
      {4, S::SwitchedOn, cw::enable_operation, 0, false, S::OperationEnabled, 4, 0},
      {5, S::OperationEnabled, cw::disable_operation, 0, false, S::SwitchedOn, 5, 0},
      {6, S::SwitchedOn, cw::shutdown, 0, false, S::ReadyToSwitchOn, 6, 0},
      {7, S::ReadyToSwitchOn, cw::disable_voltage, 0, false, S::SwitchOnDisabled, 7, 0},
      {7, S::ReadyToSwitchOn, cw::quick_stop, 0, false, S::SwitchOnDisabled, 7, 0},
      {8, S::OperationEnabled, cw::shutdown, 0, false, S::ReadyToSwitchOn, 8, 0},
      {9, S::OperationEnabled, cw::disable_voltage, 0, false, S::SwitchOnDisabled, 9, 0},
      {10, S::SwitchedOn, cw::disable_voltage, 0, false, S::SwitchOnDisabled, 10, 0},
      {10, S::SwitchedOn, cw::quick_stop, 0, false, S::SwitchOnDisabled, 10, 0},
      {11, S::OperationEnabled, cw::quick_stop, 0, false, S::QuickStopActive, 11, 0},
      {12, S::QuickStopActive, cw::disable_voltage, 0, false, S::SwitchOnDisabled, 12, 0},
      {15, S::Fault, cw::fault_reset, 0, false, S::SwitchOnDisabled, 15, 0},
      {16, S::QuickStopActive, cw::enable_operation, 0, true, S::OperationEnabled, 16, 0},
      // No transition:
      {0, S::QuickStopActive, cw::enable_operation, 0, false, S::QuickStopActive, 0, 0},  // option 0..4
      {0, S::Fault, cw::fault_reset, cw::fault_reset, false, S::Fault, 0, 0},            // no edge
      {0, S::Fault, cw::enable_operation, 0, false, S::Fault, 0, 0},
      {0, S::FaultReactionActive, cw::fault_reset, 0, false, S::FaultReactionActive, 0, 0},
      {0, S::NotReadyToSwitchOn, cw::shutdown, 0, false, S::NotReadyToSwitchOn, 0, 0},
      {0, S::SwitchOnDisabled, cw::enable_operation, 0, false, S::SwitchOnDisabled, 0, 0},
      {0, S::SwitchOnDisabled, cw::switch_on, 0, false, S::SwitchOnDisabled, 0, 0},
      {0, S::OperationEnabled, cw::enable_operation, 0, false, S::OperationEnabled, 0, 0},
      {0, S::QuickStopActive, cw::quick_stop, 0, false, S::QuickStopActive, 0, 0},
  };
  for (const Row& r : rows) {
    const Cia402Transition t = device_transition(r.from, decode_controlword(r.controlword, r.previous), r.reenable);
    EXPECT_EQ(t.to, r.to) << "transition " << r.number << " from " << to_string(r.from);
    EXPECT_EQ(t.first, r.first) << "transition " << r.number << " from " << to_string(r.from);
    EXPECT_EQ(t.second, r.second) << "transition " << r.number << " from " << to_string(r.from);
  }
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
  d.step_motor(0.02);  // the drive sees the motor stand still ...
  d.tick(hub.now());   // ... so the quick stop ends in switch on disabled (option 2)
  EXPECT_EQ(d.state(), Cia402State::SwitchOnDisabled);
}
