// lindelta_simdrives on a real vcan0, driven by the master configured from the
// same YAML: bring-up, enable, 200 CSP cycles, then SIGTERM; its candump log
// must hold every kind of frame of that exchange.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "lindelta/can/bus_log.hpp"
#include "lindelta/can/socketcan_bus.hpp"
#include "lindelta/canopen/master.hpp"
#include "lindelta/config/load.hpp"

using namespace lindelta;
using namespace std::chrono_literals;

namespace {

// Starts lindelta_simdrives --config YAML --interface vcan0 EXTRA... and gives
// it time to open its socket.
pid_t start_simdrives(const std::string& yaml, const std::vector<std::string>& extra) {
  std::vector<std::string> args = {LINDELTA_SIMDRIVES, "--config", yaml, "--interface", "vcan0"};
  args.insert(args.end(), extra.begin(), extra.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    execv(LINDELTA_SIMDRIVES, argv.data());
    _exit(127);
  }
  std::this_thread::sleep_for(300ms);
  return pid;
}

// The master the shipped config makes, in CSP, with timeouts for guest timing.
canopen::MasterConfig guest_master_config(const std::string& yaml) {
  auto cfg = master_config(load_setup(yaml).config);
  cfg.mode = DriveMode::Csp;
  cfg.bus.sdo_timeout = 2.0;
  cfg.bus.heartbeat_timeout = 2.0;
  cfg.bus.pdo_timeout_cycles = 1000;
  return cfg;
}

// SIGTERM, then the program's wait status.
int stop_simdrives(pid_t pid) {
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

}  // namespace

TEST(Vcan, SimdrivesProgramAgainstTheMaster) {
  const std::string yaml = std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml";
  const std::string log = std::string(LINDELTA_BINARY_DIR) + "/simdrives_test.log";
  can::SocketCanBus bus("vcan0");  // fails the test (throws) when there is no vcan0
  const pid_t pid = start_simdrives(yaml, {"--log", log});
  ASSERT_GE(pid, 0);
  canopen::Master m(bus, guest_master_config(yaml));
  std::string error;
  try {
    m.configure();
    m.start();
    for (std::size_t i = 0; i < 3; ++i) m.drive(i).request_enable();
    for (int k = 0; k < 200; ++k) {
      m.read(bus.now());
      if (k > 20)
        for (std::size_t i = 0; i < 3; ++i) {
          EXPECT_TRUE(m.drive(i).enabled()) << m.drive(i).reason();
          m.drive(i).set_position(m.drive(i).feedback().position);
        }
      m.write(bus.now());
      std::this_thread::sleep_for(1ms);
    }
    m.read(bus.now());
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_TRUE(m.drive(i).healthy()) << m.drive(i).reason();
      EXPECT_GT(m.drive(i).feedback().tpdos, 150u);
    }
  } catch (const std::exception& e) {
    error = e.what();
  }
  const int status = stop_simdrives(pid);
  ASSERT_TRUE(error.empty()) << error;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
  std::ifstream in(log);
  std::string line;
  int frames = 0, syncs = 0, tpdos = 0, sdo = 0, boot = 0;
  while (std::getline(in, line)) {
    can::Frame f;
    ASSERT_TRUE(can::parse_candump(line.c_str(), f)) << line;
    ++frames;
    syncs += f.id == 0x080;
    tpdos += f.id >= 0x181 && f.id <= 0x1FF;
    sdo += f.id >= 0x581 && f.id <= 0x5FF;
    boot += f.id >= 0x701 && f.id <= 0x77F && f.len == 1 && f.data[0] == 0;
  }
  EXPECT_GE(syncs, 200);
  EXPECT_GE(tpdos, 3 * 190);
  EXPECT_GT(sdo, 50);
  EXPECT_GE(boot, 3);
  std::remove(log.c_str());
}

// lindelta_simdrives --faults on vcan0: node 2 faults with EMCY 0x2310 at its
// 100th SYNC, node 3's TPDOs come one byte short from its 150th; the master
// sees both, named by node.
TEST(Vcan, SimdrivesFaultScriptReachesTheMaster) {
  const std::string yaml = std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml";
  const std::string script = std::string(LINDELTA_BINARY_DIR) + "/simdrives_faults.yaml";
  {
    std::ofstream out(script);
    out << "faults:\n"
           "  - {cycle: 100, node: 2, fault: emcy, code: 0x2310}\n"
           "  - {cycle: 150, node: 3, fault: short_tpdo}\n";
  }
  can::SocketCanBus bus("vcan0");
  const pid_t pid = start_simdrives(yaml, {"--faults", script});
  ASSERT_GE(pid, 0);
  canopen::Master m(bus, guest_master_config(yaml));
  std::string error;
  bool emcy = false, malformed = false, healthy1 = true;
  try {
    m.configure();
    m.start();
    for (std::size_t i = 0; i < 3; ++i) m.drive(i).request_enable();
    for (int k = 0; k < 400 && !(emcy && malformed); ++k) {
      m.read(bus.now());
      for (std::size_t i = 0; i < 3; ++i)
        if (m.drive(i).enabled()) m.drive(i).set_position(m.drive(i).feedback().position);
      m.write(bus.now());
      emcy = emcy || (m.drive(1).health().emcy && m.drive(1).last_emcy().code == 0x2310);
      malformed = malformed || m.drive(2).health().malformed;
      std::this_thread::sleep_for(1ms);
    }
    healthy1 = m.drive(0).healthy();
  } catch (const std::exception& e) {
    error = e.what();
  }
  const int status = stop_simdrives(pid);
  std::remove(script.c_str());
  ASSERT_TRUE(error.empty()) << error;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
  EXPECT_TRUE(emcy) << m.drive(1).reason();
  EXPECT_TRUE(malformed) << m.drive(2).reason();
  EXPECT_TRUE(healthy1) << m.drive(0).reason();
}
