#include <gtest/gtest.h>
#include <linux/can/error.h>

#include <string>

#include "lindelta/can/error_frame.hpp"
#include "lindelta/canopen/emcy.hpp"
#include "lindelta/canopen/objects.hpp"
#include "lindelta/canopen/sdo_abort.hpp"

using namespace lindelta;
using namespace lindelta::canopen;

TEST(Text, AbortCodesHaveTheirCia301Meaning) {
  EXPECT_EQ(std::string(describe_abort(0x06020000)), "object does not exist in the object dictionary");
  EXPECT_EQ(std::string(describe_abort(0x05040000)), "SDO protocol timed out");
  EXPECT_EQ(std::string(describe_abort(0x06010002)), "attempt to write a read only object");
  EXPECT_EQ(std::string(describe_abort(0x06040042)),
            "the number and length of the objects to be mapped would exceed PDO length");
  EXPECT_EQ(std::string(describe_abort(0x12345678)), "unknown abort code");
}

TEST(Text, EmcyCodesSpecificThenByClass) {
  EXPECT_EQ(std::string(describe_emcy(0x2310)), "continuous over-current");
  EXPECT_EQ(std::string(describe_emcy(0x3210)), "DC link over-voltage");
  EXPECT_EQ(std::string(describe_emcy(0x8611)), "following error");
  EXPECT_EQ(std::string(describe_emcy(0x2399)), "current");
  EXPECT_EQ(std::string(describe_emcy(0x4999)), "temperature");
  EXPECT_EQ(std::string(describe_emcy(0x8130)), "life guard or heartbeat error");
}

TEST(Text, EmcyRoundTripAndShortFrames) {
  Emcy e;
  e.code = 0x2310;
  e.register_ = 0x03;
  e.vendor = {1, 2, 3, 4, 5};
  const can::Frame f = encode_emcy(5, e);
  EXPECT_EQ(f.id, 0x085u);
  Emcy d;
  ASSERT_TRUE(decode_emcy(f, d));
  EXPECT_EQ(d.code, 0x2310);
  EXPECT_EQ(d.register_, 0x03);
  EXPECT_EQ(d.vendor[4], 5);
  can::Frame s = f;
  s.len = 2;
  EXPECT_FALSE(decode_emcy(s, d));
}

TEST(Text, ClassifiesThePredefinedConnectionSet) {
  EXPECT_EQ(classify(0x000).function, Function::Nmt);
  EXPECT_EQ(classify(0x080).function, Function::Sync);
  EXPECT_EQ(classify(0x083).function, Function::Emcy);
  EXPECT_EQ(classify(0x083).node, 3);
  EXPECT_EQ(classify(0x1A2).function, Function::Tpdo1);
  EXPECT_EQ(classify(0x202).function, Function::Rpdo1);
  EXPECT_EQ(classify(0x582).function, Function::SdoTx);
  EXPECT_EQ(classify(0x77F).function, Function::Heartbeat);
  EXPECT_EQ(classify(0x77F).node, 127);
  EXPECT_EQ(classify(0x700).function, Function::Unknown);  // node 0
  EXPECT_EQ(classify(0x7E5).function, Function::Unknown);  // LSS range
}

TEST(Text, DecodesKernelErrorFrames) {
  can::Frame f;
  f.error = true;
  f.id = CAN_ERR_BUSOFF;
  EXPECT_TRUE(can::decode_error(f).bus_off);
  EXPECT_EQ(std::string(can::describe(can::decode_error(f))), "bus-off");
  f.id = CAN_ERR_CRTL | CAN_ERR_CNT;
  f.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  f.data[6] = 130;
  f.data[7] = 7;
  const auto e = can::decode_error(f);
  EXPECT_TRUE(e.error_passive);
  EXPECT_FALSE(e.bus_off);
  EXPECT_EQ(e.tx_error_count, 130);
  EXPECT_EQ(e.rx_error_count, 7);
  f.id = CAN_ERR_ACK;
  EXPECT_TRUE(can::decode_error(f).no_ack);
  f.id = CAN_ERR_CRTL;
  f.data[1] = CAN_ERR_CRTL_TX_OVERFLOW;
  EXPECT_TRUE(can::decode_error(f).tx_overflow);
  can::Frame data_frame;
  data_frame.id = CAN_ERR_BUSOFF;  // not an error frame: nothing to decode
  EXPECT_FALSE(can::decode_error(data_frame).any());
}
