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

#include "lindelta/can/bus_log.hpp"
#include "lindelta/can/socketcan_bus.hpp"
#include "lindelta/canopen/master.hpp"
#include "lindelta/config/load.hpp"

using namespace lindelta;
using namespace std::chrono_literals;

TEST(Vcan, SimdrivesProgramAgainstTheMaster) {
  const std::string yaml = std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml";
  const std::string log = std::string(LINDELTA_BINARY_DIR) + "/simdrives_test.log";
  can::SocketCanBus bus("vcan0");  // fails the test (throws) when there is no vcan0
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl(LINDELTA_SIMDRIVES, LINDELTA_SIMDRIVES, "--config", yaml.c_str(), "--interface", "vcan0", "--log",
          log.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(300ms);  // let it open its socket
  const lindelta::Setup setup = load_setup(yaml);
  auto cfg = master_config(setup.config);
  cfg.mode = DriveMode::Csp;
  cfg.bus.sdo_timeout = 2.0;
  cfg.bus.heartbeat_timeout = 2.0;
  cfg.bus.pdo_timeout_cycles = 1000;
  canopen::Master m(bus, cfg);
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
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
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
