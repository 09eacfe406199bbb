#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "lindelta/can/bus_log.hpp"
#include "lindelta/can/inproc_bus.hpp"

using namespace lindelta::can;
using namespace std::chrono_literals;

TEST(BusLog, CandumpFormat) {
  char buf[128];
  Frame f = make_frame(0x181, 8, {0x27, 0x12, 0x01, 0x00, 0x00, 0x00, 0xE8, 0x03});
  ASSERT_GT(format_candump(f, Nanos{1436509052249713000LL}, "vcan0", buf, sizeof buf), 0u);
  EXPECT_STREQ(buf, "(1436509052.249713) vcan0 181#271201000000E803\n");
  ASSERT_GT(format_candump(make_frame(0x080, 0), Nanos{5'000'001'000LL}, "can1", buf, sizeof buf), 0u);
  EXPECT_STREQ(buf, "(5.000001) can1 080#\n");
  Frame r = make_frame(0x701, 0);
  r.rtr = true;
  format_candump(r, Nanos{0}, "vcan0", buf, sizeof buf);
  EXPECT_STREQ(buf, "(0.000000) vcan0 701#R\n");
  Frame e;
  e.error = true;
  e.id = 0x40;
  e.len = 8;
  format_candump(e, Nanos{0}, "vcan0", buf, sizeof buf);
  EXPECT_STREQ(buf, "(0.000000) vcan0 20000040#0000000000000000\n");
  EXPECT_EQ(format_candump(f, Nanos{0}, "vcan0", buf, 20), 0u);  // too small: nothing, no overflow
}

TEST(BusLog, ParseRoundTrip) {
  Frame f;
  ASSERT_TRUE(parse_candump("(1436509052.249713) vcan0 181#271201000000E803", f));
  EXPECT_EQ(f.id, 0x181u);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(f.data[6], 0xE8);
  EXPECT_EQ(f.timestamp, Nanos{1436509052249713000LL});
  char buf[128];
  format_candump(f, f.timestamp, "vcan0", buf, sizeof buf);
  EXPECT_STREQ(buf, "(1436509052.249713) vcan0 181#271201000000E803\n");
  ASSERT_TRUE(parse_candump("(1.5) x 20000040#00", f));
  EXPECT_TRUE(f.error);
  EXPECT_EQ(f.id, 0x40u);
  EXPECT_FALSE(parse_candump("(1.5) x 1234#00", f));          // 4-digit id
  EXPECT_FALSE(parse_candump("(1.5) x 181#001122334455667788", f));  // 9 bytes
  EXPECT_FALSE(parse_candump("1.5 x 181#00", f));
  EXPECT_FALSE(parse_candump("(1.5) x 181#0", f));
  EXPECT_FALSE(parse_candump("", f));
}

TEST(BusLog, LoggedBusRecordsBothDirectionsAndFlushes) {
  InProcBus hub;
  auto& a = hub.endpoint("a");
  auto& b = hub.endpoint("b");
  LoggedBus log(a, 8, false);
  hub.set_time(2s);
  ASSERT_EQ(log.send(make_frame(0x201, 2, {0x0F, 0x00})), SendStatus::Ok);
  b.send(make_frame(0x181, 1, {0x27}));
  Frame f;
  ASSERT_EQ(log.poll(f), RecvStatus::Ok);
  std::FILE* tmp = std::tmpfile();
  ASSERT_NE(tmp, nullptr);
  EXPECT_EQ(log.flush(tmp), 2u);
  std::rewind(tmp);
  char line[128];
  ASSERT_NE(std::fgets(line, sizeof line, tmp), nullptr);
  EXPECT_STREQ(line, "(2.000000) a 201#0F00\n");
  ASSERT_NE(std::fgets(line, sizeof line, tmp), nullptr);
  EXPECT_STREQ(line, "(2.000000) a 181#27\n");
  std::fclose(tmp);
  EXPECT_EQ(log.flush(nullptr), 0u);
  // A full ring drops (and counts) instead of blocking.
  for (int i = 0; i < 12; ++i) log.send(make_frame(0x100, 0));
  EXPECT_EQ(log.dropped(), 4u);
  EXPECT_EQ(log.flush(nullptr), 8u);
  log.enable(false);
  log.send(make_frame(0x100, 0));
  EXPECT_EQ(log.flush(nullptr), 0u);
}

// can-utils (installed by tools/setup.sh) reads what LoggedBus writes.
TEST(BusLog, CanUtilsLog2longReadsIt) {
  InProcBus hub;
  auto& a = hub.endpoint("vcan0");
  auto& b = hub.endpoint("other");
  LoggedBus log(a, 64, false);
  hub.set_time(Nanos{1'500'000'000LL});
  log.send(make_frame(0x201, 8, {0x0F, 0, 0x10, 0x27, 0, 0, 0xF4, 0x01}));
  log.send(make_frame(0x080, 0));
  b.send(make_frame(0x181, 8, {0x37, 0x12, 0x10, 0x27, 0, 0, 0xE8, 0x03}));
  Frame f;
  ASSERT_EQ(log.poll(f), RecvStatus::Ok);
  const std::string path = ::testing::TempDir() + "lindelta_bus_log_test.log";
  std::FILE* out = std::fopen(path.c_str(), "w");
  ASSERT_NE(out, nullptr);
  ASSERT_EQ(log.flush(out), 3u);
  std::fclose(out);
  std::FILE* p = ::popen(("log2long < " + path + " 2>&1").c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string text;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p)) text += buf;
  ASSERT_EQ(::pclose(p), 0) << "log2long (can-utils) failed: " << text;
  EXPECT_NE(text.find("(1.500000)  vcan0       201   [8]  0F 00 10 27 00 00 F4 01"), std::string::npos) << text;
  EXPECT_NE(text.find("(1.500000)  vcan0       080   [0]"), std::string::npos) << text;
  EXPECT_NE(text.find("(1.500000)  vcan0       181   [8]  37 12 10 27 00 00 E8 03"), std::string::npos) << text;
  std::remove(path.c_str());
}
