// Integration over a real kernel CAN bus (vcan0): the master and three
// simulated drives on separate SocketCAN sockets, the drives in their own
// thread. Labelled `vcan`; these tests FAIL when vcan0 cannot be opened.
#include <atomic>
#include <string>
#include <thread>

#include "lindelta/can/socketcan_bus.hpp"
#include "lindelta/sim/drive_runner.hpp"
#include "../scenario/scenario.hpp"

using namespace lindelta;
using lindelta::canopen::DriveMode;
using namespace std::chrono_literals;

namespace {

const char* iface() {
  const char* e = std::getenv("LINDELTA_VCAN");
  return e && *e ? e : "vcan0";
}

class VcanEnv : public test::Env {
 public:
  VcanEnv()
      : master_(iface()), sniffer_(iface()), drive_bus_(iface()),
        // lenient: the guest's SYNC period is its scheduler's (under TCG often
        // off 0x60C2 by more than 10 % five times in a row: strict's fault 0x6320).
        d1_(drive_bus_, test::rig_drive(1, sim::DriveProfile::lenient())),
        d2_(drive_bus_, test::rig_drive(2, sim::DriveProfile::lenient())),
        d3_(drive_bus_, test::rig_drive(3, sim::DriveProfile::lenient())),
        runner_(drive_bus_, {&d1_, &d2_, &d3_}) {
    runner_.power_on();
    thread_ = std::thread([this] { runner_.run(stop_); });
  }
  ~VcanEnv() override {
    stop_ = true;
    thread_.join();
  }
  can::Bus& master_bus() override { return master_; }
  can::Bus& sniffer() override { return sniffer_; }
  can::Nanos now() override { return master_.now(); }
  void after_write() override {}
  void pace(can::Nanos t) override {
    const can::Nanos wait = t - now();
    if (wait.count() > 0) std::this_thread::sleep_for(wait);
  }
  canopen::MasterConfig config(DriveMode mode) override {
    auto c = test::rig_config(mode);
    // Timing inside an emulated guest is meaningless: generous timeouts, protocol checks only.
    c.bus.heartbeat_timeout = 2.0;
    c.bus.sdo_timeout = 2.0;
    c.bus.pdo_timeout_cycles = 1000;
    return c;
  }

 private:
  can::SocketCanBus master_, sniffer_, drive_bus_;
  sim::SimDrive d1_, d2_, d3_;
  sim::DriveRunner runner_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace

TEST(Vcan, SocketsTalkFilterAndTimeStamp) {
  can::SocketCanBus a(iface());
  can::SocketCanBus b(iface());
  can::SocketCanBus only181(iface(), {{0x181, 0x7FF}});
  ASSERT_EQ(a.send(can::make_frame(0x182, 2, {1, 2})), can::SendStatus::Ok);
  ASSERT_EQ(a.send(can::make_frame(0x181, 3, {4, 5, 6})), can::SendStatus::Ok);
  can::Frame f;
  ASSERT_EQ(b.receive(f, 1s), can::RecvStatus::Ok);
  EXPECT_EQ(f.id, 0x182u);
  EXPECT_EQ(f.len, 2);
  EXPECT_GT(f.timestamp.count(), 0);
  ASSERT_EQ(b.receive(f, 1s), can::RecvStatus::Ok);
  EXPECT_EQ(f.id, 0x181u);
  EXPECT_EQ(f.data[2], 6);
  ASSERT_EQ(only181.receive(f, 1s), can::RecvStatus::Ok);
  EXPECT_EQ(f.id, 0x181u);  // 0x182 filtered out
  EXPECT_EQ(only181.receive(f, 20ms), can::RecvStatus::Timeout);
  EXPECT_EQ(a.receive(f, 20ms), can::RecvStatus::Timeout);  // no own frames by default
}

TEST(Vcan, Csp1000Cycles) {
  VcanEnv env;
  test::run_scenario(env, DriveMode::Csp, 1000);
}

TEST(Vcan, Cst1000Cycles) {
  VcanEnv env;
  test::run_scenario(env, DriveMode::Cst, 1000);
}

TEST(Vcan, NodeThatNeverBootsOnARealBus) {
  can::SocketCanBus master(iface());
  auto cfg = test::rig_config(DriveMode::Csp, 1);
  cfg.axes[0].node_id = 42;  // nobody answers to node 42
  cfg.bus.boot_timeout = 0.3;
  canopen::Master m(master, cfg);
  try {
    m.configure();
    FAIL() << "configure() did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("node 42: no boot-up message within 0.3 s"), std::string::npos) << e.what();
  }
}
