#include <gtest/gtest.h>

#include <string>

#include "lindelta/can/socketcan_bus.hpp"

using lindelta::can::SocketCanBus;

// Opening an interface that does not exist fails with a message naming it (on a
// kernel without CAN, the message says so instead).
TEST(SocketCan, OpeningAMissingInterfaceNamesIt) {
  try {
    SocketCanBus bus("nocan7");
    FAIL() << "opened a non-existent interface";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("SocketCAN nocan7"), std::string::npos) << m;
  }
  EXPECT_THROW(SocketCanBus(""), std::invalid_argument);
  EXPECT_THROW(SocketCanBus("an-interface-name-too-long"), std::invalid_argument);
}
