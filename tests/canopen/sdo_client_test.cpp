#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "lindelta/can/inproc_bus.hpp"
#include "lindelta/canopen/sdo_abort.hpp"
#include "lindelta/canopen/sdo_client.hpp"
#include "lindelta/sim/drive.hpp"

using namespace lindelta;
using namespace lindelta::canopen;
using namespace std::chrono_literals;

namespace {

can::Frame server(std::array<std::uint8_t, 8> d, std::uint8_t node = 2) { return can::make_frame(0x580 + node, 8, d); }
constexpr can::Nanos T0{0};
constexpr can::Nanos kTimeout = 500ms;

}  // namespace

TEST(SdoClient, ExpeditedUpload) {
  SdoClient c(2);
  ASSERT_TRUE(c.start_upload(0x6076, 0, T0, kTimeout));
  ASSERT_TRUE(c.has_request());
  const can::Frame& r = c.request();
  EXPECT_EQ(r.id, 0x602u);
  EXPECT_EQ(r.data[0], 0x40);
  EXPECT_EQ(r.data[1], 0x76);
  EXPECT_EQ(r.data[2], 0x60);
  c.request_sent();
  EXPECT_FALSE(c.start_upload(0x1000, 0, T0, kTimeout));  // busy
  c.on_frame(server({0x4B, 0x76, 0x60, 0x00, 0xF6, 0x04, 0, 0}), T0 + 1ms);  // 2 bytes: 1270
  ASSERT_EQ(c.state(), SdoState::Done);
  ASSERT_EQ(c.data().size(), 2u);
  EXPECT_EQ(c.data()[0] | c.data()[1] << 8, 1270);
}

TEST(SdoClient, ExpeditedDownloadAndServerAbort) {
  SdoClient c(2);
  const std::uint8_t v[1] = {8};
  ASSERT_TRUE(c.start_download(0x6060, 0, v, T0, kTimeout));
  EXPECT_EQ(c.request().data[0], 0x2F);  // e=1 s=1 n=3
  EXPECT_EQ(c.request().data[4], 8);
  c.request_sent();
  c.on_frame(server({0x80, 0x60, 0x60, 0x00, 0x30, 0x00, 0x09, 0x06}), T0 + 1ms);
  EXPECT_EQ(c.state(), SdoState::Aborted);
  EXPECT_TRUE(c.aborted_by_server());
  EXPECT_EQ(c.abort_code(), 0x06090030u);
  EXPECT_FALSE(c.has_request());  // no abort sent back for the server's own abort
  EXPECT_EQ(std::string(describe_abort(c.abort_code())), "invalid value for parameter");
}

TEST(SdoClient, TimeoutSendsAnAbort) {
  SdoClient c(3);
  ASSERT_TRUE(c.start_upload(0x1000, 0, T0, kTimeout));
  c.request_sent();
  c.on_time(T0 + 499ms);
  EXPECT_EQ(c.state(), SdoState::Busy);
  c.on_time(T0 + 501ms);
  EXPECT_EQ(c.state(), SdoState::TimedOut);
  EXPECT_EQ(c.abort_code(), abort_code::timeout);
  ASSERT_TRUE(c.has_request());
  EXPECT_EQ(c.request().id, 0x603u);
  EXPECT_EQ(c.request().data[0], 0x80);
  EXPECT_EQ(c.request().data[7], 0x05);
  EXPECT_EQ(c.request().data[6], 0x04);
}

TEST(SdoClient, SegmentedUploadWithToggle) {
  SdoClient c(2);
  ASSERT_TRUE(c.start_upload(0x1008, 0, T0, kTimeout));
  c.request_sent();
  c.on_frame(server({0x41, 0x08, 0x10, 0x00, 10, 0, 0, 0}), T0);
  ASSERT_TRUE(c.has_request());
  EXPECT_EQ(c.request().data[0], 0x60);  // upload segment, toggle 0
  c.request_sent();
  c.on_frame(server({0x00, 'l', 'i', 'n', 'd', 'e', 'l', 't'}), T0);
  ASSERT_TRUE(c.has_request());
  EXPECT_EQ(c.request().data[0], 0x70);  // toggle 1
  c.request_sent();
  c.on_frame(server({0x10 | (4 << 1) | 1, 'a', '!', '!', 0, 0, 0, 0}), T0);
  ASSERT_EQ(c.state(), SdoState::Done);
  EXPECT_EQ(std::string(c.data().begin(), c.data().end()), "lindelta!!");
}

TEST(SdoClient, WrongToggleAborts) {
  SdoClient c(2);
  ASSERT_TRUE(c.start_upload(0x1008, 0, T0, kTimeout));
  c.request_sent();
  c.on_frame(server({0x41, 0x08, 0x10, 0x00, 20, 0, 0, 0}), T0);
  c.request_sent();
  c.on_frame(server({0x10, 1, 2, 3, 4, 5, 6, 7}), T0);  // toggle 1 where 0 was due
  EXPECT_EQ(c.state(), SdoState::Aborted);
  EXPECT_EQ(c.abort_code(), abort_code::toggle);
  EXPECT_FALSE(c.aborted_by_server());
  ASSERT_TRUE(c.has_request());
  EXPECT_EQ(c.request().data[0], 0x80);
}

TEST(SdoClient, SegmentedDownload) {
  SdoClient c(2);
  std::vector<std::uint8_t> v(10);
  for (int i = 0; i < 10; ++i) v[i] = static_cast<std::uint8_t>(i + 1);
  ASSERT_TRUE(c.start_download(0x2000, 0, v, T0, kTimeout));
  EXPECT_EQ(c.request().data[0], 0x21);
  EXPECT_EQ(c.request().data[4], 10);
  c.request_sent();
  c.on_frame(server({0x60, 0x00, 0x20, 0x00, 0, 0, 0, 0}), T0);
  ASSERT_TRUE(c.has_request());
  EXPECT_EQ(c.request().data[0], 0x00);  // toggle 0, 7 bytes, more to come
  EXPECT_EQ(c.request().data[7], 7);
  c.request_sent();
  c.on_frame(server({0x20, 0, 0, 0, 0, 0, 0, 0}), T0);
  ASSERT_TRUE(c.has_request());
  EXPECT_EQ(c.request().data[0], 0x10 | (4 << 1) | 1);  // toggle 1, 3 bytes, last
  EXPECT_EQ(c.request().data[3], 10);
  c.request_sent();
  c.on_frame(server({0x30, 0, 0, 0, 0, 0, 0, 0}), T0);
  EXPECT_EQ(c.state(), SdoState::Done);
}

TEST(SdoClient, ShortOrUnknownAnswersAbortCleanly) {
  SdoClient c(2);
  ASSERT_TRUE(c.start_upload(0x6041, 0, T0, kTimeout));
  c.request_sent();
  can::Frame s = server({0x4B, 0x41, 0x60, 0, 0, 0, 0, 0});
  s.len = 3;
  c.on_frame(s, T0);
  EXPECT_EQ(c.state(), SdoState::Aborted);
  EXPECT_EQ(c.abort_code(), abort_code::bad_command);
  ASSERT_TRUE(c.start_upload(0x6041, 0, T0, kTimeout));
  c.request_sent();
  c.on_frame(server({0xC0, 0x41, 0x60, 0, 0, 0, 0, 0}), T0);  // block transfer: not ours
  EXPECT_EQ(c.state(), SdoState::Aborted);
  ASSERT_TRUE(c.start_upload(0x6041, 0, T0, kTimeout));
  c.request_sent();
  // An answer for another object: a late one to an earlier request, ignored.
  c.on_frame(server({0x4B, 0x64, 0x60, 0, 0x12, 0x34, 0, 0}), T0);
  EXPECT_EQ(c.state(), SdoState::Busy);
  c.on_frame(server({0x60, 0x64, 0x60, 0, 0, 0, 0, 0}), T0);  // a download's, also for another object
  EXPECT_EQ(c.state(), SdoState::Busy);
  c.on_frame(server({0x4B, 0x41, 0x60, 0, 0x37, 0x02, 0, 0}), T0);  // ours
  ASSERT_EQ(c.state(), SdoState::Done);
  EXPECT_EQ(c.data()[0], 0x37);
  ASSERT_TRUE(c.start_upload(0x6041, 0, T0, kTimeout));
  c.request_sent();
  c.on_frame(server({0xE0, 0x41, 0x60, 0, 0, 0, 0, 0}), T0);  // no such command specifier
  EXPECT_EQ(c.state(), SdoState::Aborted);
  EXPECT_EQ(c.abort_code(), abort_code::bad_command);
  ASSERT_TRUE(c.start_upload(0x6041, 0, T0, kTimeout));
  c.request_sent();
  c.on_frame(server({0x4B, 0x41, 0x60, 0, 0, 0, 0, 0}, 3), T0);  // another node: ignored
  EXPECT_EQ(c.state(), SdoState::Busy);
}

TEST(SdoClient, OversizedSegmentedUploadAborts) {
  SdoClient c(2);
  ASSERT_TRUE(c.start_upload(0x1008, 0, T0, kTimeout));
  c.request_sent();
  c.on_frame(server({0x41, 0x08, 0x10, 0x00, 0x00, 0x10, 0, 0}), T0);  // 4096 bytes
  EXPECT_EQ(c.state(), SdoState::Aborted);
  EXPECT_EQ(c.abort_code(), abort_code::out_of_memory);
}

// The client against the simulated drive's SDO server, over the in-process bus.
TEST(SdoClient, AgainstTheSimulatedServerSegmentedBothWays) {
  can::InProcBus hub;
  auto& m = hub.endpoint("master");
  auto& de = hub.endpoint("drive");
  sim::DriveParams p;
  p.node = 4;
  sim::SimDrive drive(de, p);
  drive.power_on(hub.now());
  hub.advance(50ms);
  drive.tick(hub.now());
  can::Frame f;
  while (m.poll(f) == can::RecvStatus::Ok) {}
  SdoClient c(4);
  auto run = [&] {
    for (int i = 0; i < 100 && (c.state() == SdoState::Busy || c.has_request()); ++i) {
      if (c.has_request() && m.send(c.request()) == can::SendStatus::Ok) c.request_sent();
      drive.process(hub.now());
      while (m.poll(f) == can::RecvStatus::Ok) c.on_frame(f, hub.now());
    }
  };
  ASSERT_TRUE(c.start_upload(0x1008, 0, hub.now(), kTimeout));
  run();
  ASSERT_EQ(c.state(), SdoState::Done);
  EXPECT_EQ(std::string(c.data().begin(), c.data().end()), "lindelta simulated CiA 402 drive");
  std::vector<std::uint8_t> blob(23);
  for (std::size_t i = 0; i < blob.size(); ++i) blob[i] = static_cast<std::uint8_t>(3 * i + 1);
  ASSERT_TRUE(c.start_download(0x2000, 0, blob, hub.now(), kTimeout));
  run();
  ASSERT_EQ(c.state(), SdoState::Done);
  ASSERT_TRUE(c.start_upload(0x2000, 0, hub.now(), kTimeout));
  run();
  ASSERT_EQ(c.state(), SdoState::Done);
  EXPECT_EQ(std::vector<std::uint8_t>(c.data().begin(), c.data().end()), blob);
  ASSERT_TRUE(c.start_upload(0x5555, 0, hub.now(), kTimeout));
  run();
  EXPECT_EQ(c.state(), SdoState::Aborted);
  EXPECT_EQ(c.abort_code(), abort_code::no_object);
  ASSERT_TRUE(c.start_upload(0x6076, 7, hub.now(), kTimeout));
  run();
  EXPECT_EQ(c.abort_code(), abort_code::no_subindex);
}
