// lindelta's CANopen master against an independent SDO server and NMT slave:
// a python-canopen LocalNode (tests/interop/canopen_local_node.py, object
// dictionary local_node.eds) on a real vcan0. The master's blocking SDO
// helpers (its SdoClient underneath) upload and download expedited and
// segmented, python-canopen's aborts come back decoded with their CiA 301
// codes, a sniffer checks which protocol each transfer used, and release()'s
// NMT command shows in the node's heartbeat. The python side checks what it
// received and exits non-zero if that is wrong. Labelled vcan.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "lindelta/can/socketcan_bus.hpp"
#include "lindelta/canopen/master.hpp"
#include "lindelta/canopen/sdo_abort.hpp"

using namespace lindelta;
using namespace std::chrono_literals;
namespace ac = canopen::abort_code;

namespace {

constexpr int kNode = 5;
constexpr std::uint32_t kHeartbeat = 0x700 + kNode, kSdoRx = 0x600 + kNode, kSdoTx = 0x580 + kNode;

// Every frame the sniffer has queued since the last call (it sees both directions).
std::vector<can::Frame> drain(can::SocketCanBus& sniffer) {
  std::vector<can::Frame> out;
  can::Frame f;
  while (sniffer.receive(f, can::Nanos{20'000'000}) == can::RecvStatus::Ok) out.push_back(f);
  return out;
}

std::vector<can::Frame> only(const std::vector<can::Frame>& frames, std::uint32_t id) {
  std::vector<can::Frame> out;
  for (const can::Frame& f : frames)
    if (f.id == id) out.push_back(f);
  return out;
}

// Waits (lenient: guest time is meaningless) for a frame of `id` that `match` accepts.
bool wait_for(can::SocketCanBus& sniffer, std::uint32_t id, const std::function<bool(const can::Frame&)>& match,
              std::chrono::seconds timeout = 60s) {
  const can::Nanos end = sniffer.now() + timeout;
  can::Frame f;
  while (sniffer.now() < end)
    if (sniffer.receive(f, can::Nanos{100'000'000}) == can::RecvStatus::Ok && f.id == id && match(f)) return true;
  return false;
}

bool heartbeat_is(const can::Frame& f, std::uint8_t state) { return f.len == 1 && f.data[0] == state; }

// The SdoError a call throws, checked for the CiA 301 code and its meaning in what().
void expect_abort(const std::function<void()>& call, std::uint16_t index, std::uint8_t sub, std::uint32_t code) {
  try {
    call();
    ADD_FAILURE() << "no SdoError for 0x" << std::hex << index;
  } catch (const canopen::SdoError& e) {
    EXPECT_EQ(e.failure(), canopen::SdoFailure::AbortedByDrive) << e.what();
    EXPECT_EQ(e.abort_code(), code) << e.what();
    EXPECT_EQ(e.node(), kNode);
    EXPECT_EQ(e.index(), index);
    EXPECT_EQ(e.subindex(), sub);
    EXPECT_NE(std::string(e.what()).find(canopen::describe_abort(code)), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Interop, LindeltaMasterAgainstPythonCanopenLocalNode) {
  can::SocketCanBus sniffer("vcan0");  // before the node starts: it must see the boot-up
  can::SocketCanBus bus("vcan0");
  const std::string script = std::string(LINDELTA_SOURCE_DIR) + "/tests/interop/canopen_local_node.py";
  const std::string eds = std::string(LINDELTA_SOURCE_DIR) + "/tests/interop/local_node.eds";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl(LINDELTA_CANOPEN_PYTHON, LINDELTA_CANOPEN_PYTHON, script.c_str(), "--eds", eds.c_str(), "--interface",
          "vcan0", "--node", "5", static_cast<char*>(nullptr));
    _exit(127);
  }
  std::string error;
  try {
    EXPECT_TRUE(wait_for(sniffer, kHeartbeat, [](const can::Frame& f) { return heartbeat_is(f, 0x00); }))
        << "no boot-up from the python-canopen node";
    EXPECT_TRUE(wait_for(sniffer, kHeartbeat, [](const can::Frame& f) { return heartbeat_is(f, 0x05); }))
        << "no operational heartbeat from the python-canopen node";

    canopen::MasterConfig cfg;
    canopen::AxisConfig axis;
    axis.node_id = kNode;
    axis.counts_per_rev = 4096;
    axis.pulley_radius = 0.03;
    cfg.axes = {axis};
    cfg.produce_heartbeat = false;
    cfg.bus.sdo_timeout = 5.0;
    canopen::Master m(bus, cfg);
    drain(sniffer);

    // Expedited uploads (sizes 4 and 2 zero-extended), one of a record's sub-indices.
    EXPECT_EQ(m.sdo_read_u32(kNode, 0x1000, 0), 0x000F0191u);
    EXPECT_EQ(m.sdo_read_u32(kNode, 0x1018, 4), 0xCAFE0005u);
    EXPECT_EQ(m.sdo_read_u32(kNode, 0x2003, 0), 0xBEEFu);
    EXPECT_EQ(m.sdo_read_u32(kNode, 0x2004, 0), static_cast<std::uint32_t>(-5));

    // Segmented upload: 37 bytes = 6 segments, toggle alternating.
    drain(sniffer);
    const std::vector<std::uint8_t> name = m.sdo_upload(kNode, 0x1008, 0);
    EXPECT_EQ(std::string(name.begin(), name.end()), "python-canopen LocalNode for lindelta");
    {
      const auto frames = drain(sniffer);
      const auto req = only(frames, kSdoRx), ans = only(frames, kSdoTx);
      ASSERT_EQ(req.size(), 7u);
      ASSERT_EQ(ans.size(), 7u);
      EXPECT_EQ(req[0].data[0], 0x40);  // initiate upload
      EXPECT_EQ(ans[0].data[0] & 0xE3, 0x41);  // segmented, size indicated
      for (std::size_t k = 1; k < req.size(); ++k) EXPECT_EQ(req[k].data[0], k % 2 ? 0x60 : 0x70) << "segment " << k;
      EXPECT_EQ(ans.back().data[0] & 0x01, 1) << "last segment has c set";
    }

    // Expedited downloads read back, and their initiate frames.
    m.sdo_write(kNode, 0x2000, 0, 0xA5C30F01u, 4);
    EXPECT_EQ(m.sdo_read_u32(kNode, 0x2000, 0), 0xA5C30F01u);
    m.sdo_write(kNode, 0x2004, 0, static_cast<std::uint32_t>(-123456), 4);
    EXPECT_EQ(static_cast<std::int32_t>(m.sdo_read_u32(kNode, 0x2004, 0)), -123456);
    {
      const auto req = only(drain(sniffer), kSdoRx);
      ASSERT_GE(req.size(), 1u);
      EXPECT_EQ(req[0].data[0], 0x23);  // expedited, size indicated, 4 bytes
    }

    // Segmented downloads (a string, a 100-byte domain) read back.
    const std::string text = "written by lindelta's SDO client, segmented";
    m.sdo_download(kNode, 0x2001, 0, {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
    {
      const auto req = only(drain(sniffer), kSdoRx);
      ASSERT_EQ(req.size(), 1u + (text.size() + 6) / 7);
      EXPECT_EQ(req[0].data[0], 0x21);  // segmented, size indicated
      EXPECT_EQ(req[0].data[4], text.size());
      EXPECT_EQ(req.back().data[0] & 0x01, 1) << "last segment has c set";
    }
    const std::vector<std::uint8_t> back = m.sdo_upload(kNode, 0x2001, 0);
    EXPECT_EQ(std::string(back.begin(), back.end()), text);
    std::vector<std::uint8_t> blob(100);
    for (std::size_t k = 0; k < blob.size(); ++k) blob[k] = static_cast<std::uint8_t>(k);
    m.sdo_download(kNode, 0x2002, 0, blob);
    EXPECT_EQ(m.sdo_upload(kNode, 0x2002, 0), blob);

    // python-canopen's aborts, decoded.
    expect_abort([&] { m.sdo_upload(kNode, 0x3000, 0); }, 0x3000, 0, ac::no_object);
    expect_abort([&] { m.sdo_write(kNode, 0x3000, 0, 1, 4); }, 0x3000, 0, ac::no_object);
    expect_abort([&] { m.sdo_upload(kNode, 0x1018, 9); }, 0x1018, 9, ac::no_subindex);
    expect_abort([&] { m.sdo_write(kNode, 0x2003, 0, 1, 2); }, 0x2003, 0, ac::read_only);
    EXPECT_EQ(m.sdo_try_write(kNode, 0x2003, 0, 1, 2), ac::read_only);
    EXPECT_EQ(m.sdo_try_write(kNode, 0x2000, 0, 1, 2), ac::length_mismatch);  // 2 bytes for an UNSIGNED32
    EXPECT_EQ(m.sdo_read_u32(kNode, 0x2000, 0), 0xA5C30F01u) << "a refused write changed nothing";

    // NMT: release() sends enter pre-operational; the node's heartbeat says so.
    drain(sniffer);
    EXPECT_TRUE(m.release().ok());
    EXPECT_TRUE(wait_for(sniffer, kHeartbeat, [](const can::Frame& f) { return heartbeat_is(f, 0x7F); }))
        << "no pre-operational heartbeat after release()";
    EXPECT_EQ(m.sdo_read_u32(kNode, 0x1017, 0), 50u) << "SDO still served in pre-operational";
    m.sdo_write(kNode, 0x2010, 0, 1, 1);  // done: the node checks its side and exits
  } catch (const std::exception& e) {
    error = e.what();
  }
  int status = 0;
  if (!error.empty()) kill(pid, SIGTERM);
  waitpid(pid, &status, 0);
  ASSERT_TRUE(error.empty()) << error;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the python-canopen node's own checks failed (status "
                                                              << status << ")";
}
