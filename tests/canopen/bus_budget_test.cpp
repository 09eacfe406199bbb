#include <gtest/gtest.h>

#include "lindelta/canopen/bus_budget.hpp"
#include "lindelta/canopen/pdo.hpp"

using namespace lindelta;
using namespace lindelta::canopen;

TEST(BusBudget, FrameBitsAsInCanopenMd) {
  EXPECT_EQ(frame_bits(0).nominal, 47);
  EXPECT_EQ(frame_bits(0).worst, 55);
  EXPECT_EQ(frame_bits(8).nominal, 111);
  EXPECT_EQ(frame_bits(8).worst, 135);
  EXPECT_EQ(frame_bits(4).nominal, 79);
  EXPECT_EQ(frame_bits(4).worst, 79 + 16);  // floor((34 + 32 - 1) / 4) = 16
}

TEST(BusBudget, ThreeDrivesOneRpdoOneTpdoAndSync) {
  PdoLayout l;
  l.rpdo_bytes = {default_rpdo(DriveMode::Csp).bytes(), 0, 0, 0};
  l.tpdo_bytes = {default_tpdo().bytes(), 0, 0, 0};
  ASSERT_EQ(l.rpdo_bytes[0], 8);
  ASSERT_EQ(l.tpdo_bytes[0], 8);
  const BusBudget b = bus_budget(l, 3, 1000.0, 1e6);
  EXPECT_EQ(b.frames, 7);
  EXPECT_EQ(b.bits_nominal, 713);
  EXPECT_EQ(b.bits_worst, 865);
  EXPECT_NEAR(b.load_nominal, 0.713, 1e-12);
  EXPECT_NEAR(b.load_worst, 0.865, 1e-12);
  EXPECT_NEAR(b.min_cycle_nominal, 713e-6, 1e-15);
  EXPECT_NEAR(b.min_cycle_worst, 865e-6, 1e-15);
  EXPECT_TRUE(b.fits());
}

TEST(BusBudget, AVelocityTpdoDoesNotFitAt1kHz) {
  PdoLayout l;
  l.tpdo_bytes = {8, velocity_tpdo().bytes(), 0, 0};
  const BusBudget b = bus_budget(l, 3, 1000.0, 1e6);
  EXPECT_EQ(b.bits_worst, 865 + 3 * (79 + 16));
  EXPECT_FALSE(b.fits());
  EXPECT_TRUE(bus_budget(l, 3, 500.0, 1e6).fits());
}

TEST(BusBudget, CstRpdoIsShorter) {
  PdoLayout l;
  l.rpdo_bytes = {default_rpdo(DriveMode::Cst).bytes(), 0, 0, 0};
  EXPECT_EQ(l.rpdo_bytes[0], 4);
  EXPECT_EQ(bus_budget(l, 3, 1000.0, 1e6).bits_nominal, 3 * (79 + 111) + 47);
}
