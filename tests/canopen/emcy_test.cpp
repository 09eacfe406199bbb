// EMCY per CiA 301: the error code's class, the error register's bits, which
// EMCYs stop a run, and how the master records and acts on them.
#include <gtest/gtest.h>

#include "lindelta/canopen/emcy.hpp"
#include "rig.hpp"

using namespace lindelta;
using namespace lindelta::canopen;
using lindelta::test::Rig;
using lindelta::test::rig_config;

TEST(Emcy, ErrorCodeClasses) {
  const struct { std::uint16_t code; EmcyClass c; } table[] = {
      {0x0000, EmcyClass::ErrorReset},        {0x1000, EmcyClass::Generic},
      {0x2310, EmcyClass::Current},           {0x2120, EmcyClass::Current},
      {0x3210, EmcyClass::Voltage},           {0x4310, EmcyClass::Temperature},
      {0x5530, EmcyClass::DeviceHardware},    {0x6100, EmcyClass::DeviceSoftware},
      {0x6320, EmcyClass::DeviceSoftware},    {0x7121, EmcyClass::AdditionalModules},
      {0x8110, EmcyClass::Communication},     {0x8130, EmcyClass::Communication},
      {0x8210, EmcyClass::Protocol},          {0x8250, EmcyClass::Protocol},
      {0x8611, EmcyClass::Monitoring},        {0x8400, EmcyClass::Monitoring},
      {0x9000, EmcyClass::External},          {0xF001, EmcyClass::AdditionalFunctions},
      {0xFF42, EmcyClass::DeviceSpecific},    {0x0F00, EmcyClass::Unknown},
      {0x1100, EmcyClass::Generic},           {0xA000, EmcyClass::Unknown},
  };
  for (const auto& row : table) EXPECT_EQ(emcy_class(row.code), row.c) << std::hex << row.code;
  EXPECT_STREQ(to_string(EmcyClass::Temperature), "temperature");
}

TEST(Emcy, ErrorRegisterBits) {
  EXPECT_EQ(describe_error_register(0x00), "none");
  EXPECT_EQ(describe_error_register(0x03), "generic, current");
  EXPECT_EQ(describe_error_register(0x91), "generic, communication, manufacturer");
  EXPECT_EQ(describe_error_register(0x28), "temperature, device profile");
}

TEST(Emcy, WhichOnesStopTheRun) {
  const EmcyPolicy def;
  auto e = [](std::uint16_t code, std::uint8_t reg) { Emcy m; m.code = code; m.register_ = reg; return m; };
  EXPECT_TRUE(emcy_stops(def, e(0x2310, 0x03), false));   // generic bit: an error
  EXPECT_FALSE(emcy_stops(def, e(0x4210, 0x08), false));  // temperature warning, no generic bit
  EXPECT_FALSE(emcy_stops(def, e(0xFF01, 0x80), false));  // manufacturer warning
  EXPECT_TRUE(emcy_stops(def, e(0x4210, 0x08), true));    // but not from a drive in Fault
  EXPECT_FALSE(emcy_stops(def, e(0x0000, 0x00), true));   // error reset never stops
  EmcyPolicy hot;
  hot.stop_classes = EmcyPolicy::bit(EmcyClass::Temperature);
  EXPECT_TRUE(emcy_stops(hot, e(0x4210, 0x08), false));
  EXPECT_FALSE(emcy_stops(hot, e(0x8110, 0x10), false));
  EmcyPolicy comm;
  comm.stop_register_bits = error_register::generic | error_register::communication;
  EXPECT_TRUE(emcy_stops(comm, e(0x8110, 0x10), false));
  EmcyPolicy none;
  none.stop_register_bits = 0;
  EXPECT_FALSE(emcy_stops(none, e(0x2310, 0x03), false));
}

namespace {

void emcy(Rig& rig, int node, std::uint16_t code, std::uint8_t reg) {
  Emcy e;
  e.code = code;
  e.register_ = reg;
  rig.master_ep.deliver(encode_emcy(static_cast<std::uint8_t>(node), e));
}

}  // namespace

TEST(MasterEmcy, WarningsAreRecordedNotFatalAndErrorResetClearsThem) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  for (int k = 0; k < 10; ++k) rig.cycle();
  const std::uint64_t before = rig.master->emcy_count();
  const can::Nanos t = rig.hub.now();
  emcy(rig, 2, 0x4210, error_register::temperature);  // excess temperature: a warning
  rig.cycle();
  EXPECT_TRUE(rig.master->healthy()) << rig.master->reason();
  EXPECT_TRUE(rig.proxy(1).health().emcy_warning);
  EXPECT_FALSE(rig.proxy(1).health().emcy);
  ASSERT_EQ(rig.master->emcy_count(), before + 1);
  const EmcyRecord& w = rig.master->emcy_log().back();
  EXPECT_EQ(w.node, 2);
  EXPECT_EQ(w.time, t);
  EXPECT_EQ(w.emcy.code, 0x4210);
  EXPECT_FALSE(w.stops);
  emcy(rig, 2, 0x0000, 0x00);  // error reset
  rig.cycle();
  EXPECT_FALSE(rig.proxy(1).health().emcy_warning);
  EXPECT_EQ(rig.master->emcy_log().back().emcy.code, 0x0000);
  EXPECT_FALSE(rig.master->emcy_log().back().stops);
  EXPECT_TRUE(rig.master->healthy());
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(rig.proxy(i).enabled());
}

TEST(MasterEmcy, AnErrorStopsAndStaysLatchedThroughAnErrorReset) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  emcy(rig, 3, 0x3220, error_register::generic | error_register::voltage);
  rig.cycle();
  EXPECT_FALSE(rig.master->healthy());
  EXPECT_TRUE(rig.proxy(2).health().emcy);
  EXPECT_TRUE(rig.master->emcy_log().back().stops);
  EXPECT_NE(std::string(rig.proxy(2).reason()).find("EMCY 0x3220"), std::string::npos);
  emcy(rig, 3, 0x0000, 0x00);
  rig.cycle();
  EXPECT_TRUE(rig.proxy(2).health().emcy);  // the stop it began is not undone
  rig.proxy(2).clear_events();
  rig.cycle();
  EXPECT_TRUE(rig.proxy(2).healthy()) << rig.proxy(2).reason();
}

TEST(MasterEmcy, ClassesThatStopAreConfigurable) {
  auto cfg = rig_config(DriveMode::Csp);
  cfg.emcy.stop_classes = EmcyPolicy::bit(EmcyClass::Temperature);
  Rig rig(cfg);
  rig.bring_up();
  emcy(rig, 1, 0x4210, error_register::temperature);
  rig.cycle();
  EXPECT_TRUE(rig.proxy(0).health().emcy);
  EXPECT_FALSE(rig.master->healthy());
}

TEST(MasterEmcy, ADrivesFaultEmcyStops) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  ASSERT_GE(rig.enable_all(), 0);
  rig.drive(0).inject_fault(0x2310);  // the simulated drive's EMCY (error register with the generic bit)
  rig.cycle();
  rig.cycle();
  EXPECT_TRUE(rig.proxy(0).health().emcy);
  ASSERT_GE(rig.master->emcy_log().size(), 1u);
  EXPECT_EQ(rig.master->emcy_log().back().emcy.code, 0x2310);
  EXPECT_TRUE(rig.master->emcy_log().back().stops);
}

TEST(MasterEmcy, TheLogKeepsTheFirstAndCountsAll) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  for (int k = 0; k < 100; ++k) {
    emcy(rig, 1, static_cast<std::uint16_t>(0xFF00 + k), error_register::manufacturer);
    rig.cycle();
  }
  EXPECT_EQ(rig.master->emcy_count(), 100u);
  ASSERT_EQ(rig.master->emcy_log().size(), Master::emcy_log_capacity);
  EXPECT_EQ(rig.master->emcy_log()[0].emcy.code, 0xFF00);
  EXPECT_EQ(rig.master->emcy_log()[63].emcy.code, 0xFF3F);
  EXPECT_TRUE(rig.master->healthy()) << rig.master->reason();  // all warnings
}
