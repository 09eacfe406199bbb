// One simulated drive on the in-process bus with a "master" endpoint that
// sees every frame it sends, time advancing in 1 ms steps (frames handled,
// the drive's own motor stepped). For the drive's CiA 301 / 402 tests.
#pragma once
#include <gtest/gtest.h>

#include <chrono>
#include <vector>

#include "lindelta/can/inproc_bus.hpp"
#include "lindelta/canopen/emcy.hpp"
#include "lindelta/canopen/pdo.hpp"
#include "lindelta/sim/drive.hpp"

namespace lindelta::test {

using namespace std::chrono_literals;

struct DriveBench {
  static constexpr std::uint8_t kNode = 7;
  can::InProcBus hub;
  can::InProcEndpoint& m = hub.endpoint("master");
  can::InProcEndpoint& e = hub.endpoint("drive");
  sim::SimDrive d;
  std::vector<can::Frame> got;  // what the drive sent since the last take()

  static sim::DriveParams params(const sim::DriveProfile& prof) {
    sim::DriveParams p;
    p.node = kNode;
    p.profile = prof;
    return p;
  }
  explicit DriveBench(const sim::DriveProfile& prof = sim::DriveProfile::lenient()) : d(e, params(prof)) {
    d.power_on(hub.now());
    for (int k = 0; k < 5000 && d.nmt_state() == canopen::NmtState::Unknown; ++k) step();
    take();
  }
  // 1 ms: the drive takes what was sent and ticks (sending at this time), its
  // motor moves, time goes on.
  void step(bool sync = false) {
    if (sync) m.send(can::make_frame(0x080, 0));
    d.process(hub.now());
    d.step_motor(1e-3);
    hub.advance(1ms);
    can::Frame f;
    while (m.poll(f) == can::RecvStatus::Ok) got.push_back(f);
  }
  void run(int ms, bool sync = false) {
    for (int k = 0; k < ms; ++k) step(sync);
  }
  std::vector<can::Frame> take() {
    can::Frame f;
    while (m.poll(f) == can::RecvStatus::Ok) got.push_back(f);
    std::vector<can::Frame> out;
    out.swap(got);
    return out;
  }
  static int count(const std::vector<can::Frame>& v, std::uint32_t id) {
    int n = 0;
    for (const auto& f : v) n += f.id == id;
    return n;
  }
  // The EMCYs among frames, in order.
  static std::vector<canopen::Emcy> emcys(const std::vector<can::Frame>& v, std::uint32_t id = 0x080 + kNode) {
    std::vector<canopen::Emcy> out;
    for (const auto& f : v) {
      canopen::Emcy x;
      if (f.id == id && canopen::decode_emcy(f, x)) out.push_back(x);
    }
    return out;
  }
  void nmt(canopen::NmtCommand c) {
    m.send(can::make_frame(0, 2, {static_cast<std::uint8_t>(c), kNode}));
    step();
  }
  std::uint32_t read(std::uint16_t i, std::uint8_t s) {
    std::uint32_t v = 0;
    EXPECT_EQ(d.read(i, s, v), 0u) << std::hex << i << ":" << int(s);
    return v;
  }
  // RPDO1 / TPDO1 as the master maps them, synchronous; mode set; operational; enabled.
  void setup(std::int8_t mode) {
    using namespace canopen;
    const PdoMapping rp = default_rpdo(mode == mode_csp ? DriveMode::Csp : DriveMode::Cst), tp = default_tpdo();
    ASSERT_EQ(d.write(0x1400, 1, 0x80000207), 0u);
    ASSERT_EQ(d.write(0x1400, 2, 1), 0u);
    ASSERT_EQ(d.write(0x1600, 0, 0), 0u);
    for (int i = 0; i < rp.count; ++i) ASSERT_EQ(d.write(0x1600, static_cast<std::uint8_t>(i + 1), rp.entry[i].encoded()), 0u);
    ASSERT_EQ(d.write(0x1600, 0, rp.count), 0u);
    ASSERT_EQ(d.write(0x1400, 1, 0x207), 0u);
    ASSERT_EQ(d.write(0x1800, 1, 0x80000187), 0u);
    ASSERT_EQ(d.write(0x1800, 2, 1), 0u);
    ASSERT_EQ(d.write(0x1A00, 0, 0), 0u);
    for (int i = 0; i < tp.count; ++i) ASSERT_EQ(d.write(0x1A00, static_cast<std::uint8_t>(i + 1), tp.entry[i].encoded()), 0u);
    ASSERT_EQ(d.write(0x1A00, 0, tp.count), 0u);
    ASSERT_EQ(d.write(0x1800, 1, 0x187), 0u);
    ASSERT_EQ(d.write(0x1801, 1, 0x80000287), 0u);  // TPDO2 (statusword + mode) off
    ASSERT_EQ(d.write(0x6060, 0, static_cast<std::uint8_t>(mode)), 0u);
    for (int k = 0; k < 100 && d.mode() != mode; ++k) step();
    ASSERT_EQ(d.mode(), mode);
    nmt(NmtCommand::Start);
    ASSERT_EQ(d.nmt_state(), NmtState::Operational);
    for (std::uint16_t c : {0x06, 0x07, 0x0F}) ASSERT_EQ(d.write(0x6040, 0, c), 0u);
    ASSERT_EQ(d.state(), Cia402State::OperationEnabled);
    take();
  }
  // RPDO1 (controlword 0x0F + target) then SYNC, 1 ms.
  void cycle(std::int32_t target = 0, std::int16_t torque = 0, std::uint16_t controlword = 0x0F) {
    can::Frame r = can::make_frame(0x207, 8);
    canopen::put_le(&r.data[0], controlword, 2);
    if (d.mode() == canopen::mode_csp) {
      canopen::put_le(&r.data[2], static_cast<std::uint32_t>(target), 4);
      canopen::put_le(&r.data[6], static_cast<std::uint16_t>(torque), 2);
    } else {
      r.len = 4;
      canopen::put_le(&r.data[2], static_cast<std::uint16_t>(torque), 2);
    }
    m.send(r);
    step(true);
  }
};

}  // namespace lindelta::test
