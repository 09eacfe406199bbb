#include <gtest/gtest.h>

#include "lindelta/can/inproc_bus.hpp"

using namespace lindelta::can;
using namespace std::chrono_literals;

TEST(InProcBus, DeliversToEveryOtherEndpointInOrder) {
  InProcBus hub;
  auto& a = hub.endpoint("a");
  auto& b = hub.endpoint("b");
  auto& c = hub.endpoint("c");
  ASSERT_EQ(a.send(make_frame(0x181, 2, {1, 2})), SendStatus::Ok);
  ASSERT_EQ(a.send(make_frame(0x182, 1, {3})), SendStatus::Ok);
  Frame f;
  EXPECT_EQ(a.poll(f), RecvStatus::Timeout);  // no echo to the sender
  for (auto* e : {&b, &c}) {
    ASSERT_EQ(e->poll(f), RecvStatus::Ok);
    EXPECT_EQ(f.id, 0x181u);
    EXPECT_EQ(f.len, 2);
    EXPECT_EQ(f.data[1], 2);
    ASSERT_EQ(e->poll(f), RecvStatus::Ok);
    EXPECT_EQ(f.id, 0x182u);
    EXPECT_EQ(e->poll(f), RecvStatus::Timeout);
  }
}

TEST(InProcBus, BlockingReceiveRunsIdleAndAdvancesVirtualTime) {
  InProcBus hub(16, 100us);
  auto& a = hub.endpoint("a");
  auto& b = hub.endpoint("b");
  int idles = 0;
  hub.set_idle([&] {
    if (++idles == 30) b.send(make_frame(0x700 + 5, 1));
  });
  Frame f;
  ASSERT_EQ(a.receive(f, 1s), RecvStatus::Ok);
  EXPECT_EQ(f.id, 0x705u);
  EXPECT_EQ(hub.now(), 29 * 100us);
  EXPECT_EQ(f.timestamp, hub.now());
  const Nanos t = hub.now();
  hub.set_idle({});
  EXPECT_EQ(a.receive(f, 5ms), RecvStatus::Timeout);
  EXPECT_EQ(hub.now() - t, 5ms);
}

TEST(InProcBus, FullQueueDropsAndCounts) {
  InProcBus hub(4);
  auto& a = hub.endpoint("a");
  auto& b = hub.endpoint("b");
  for (int i = 0; i < 6; ++i) ASSERT_EQ(a.send(make_frame(0x100 + i, 0)), SendStatus::Ok);
  EXPECT_EQ(b.queued(), 4u);
  EXPECT_EQ(b.dropped(), 2u);
  Frame f;
  ASSERT_EQ(b.poll(f), RecvStatus::Ok);
  EXPECT_EQ(f.id, 0x100u);
}

TEST(InProcBus, InjectedSendFailures) {
  InProcBus hub;
  auto& a = hub.endpoint("a");
  auto& b = hub.endpoint("b");
  a.fail_next_sends(2);
  EXPECT_EQ(a.send(make_frame(1, 0)), SendStatus::BufferFull);
  EXPECT_EQ(a.send(make_frame(1, 0)), SendStatus::BufferFull);
  EXPECT_EQ(a.send(make_frame(1, 0)), SendStatus::Ok);
  EXPECT_EQ(b.queued(), 1u);
  Frame e;
  e.error = true;
  EXPECT_EQ(a.send(e), SendStatus::Error);  // error frames are never sent
}
