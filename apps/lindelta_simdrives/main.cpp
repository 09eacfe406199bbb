// lindelta_simdrives: three simulated CiA 402 drives on a SocketCAN interface,
// configured from the same YAML as lindelta_ctrl (node ids, encoder counts,
// rated and max torque, motor inertia and friction), so that lindelta_ctrl can
// be pointed at the interface as if real drives were there.
//
//   lindelta_simdrives [--config FILE] [--interface IF] [--log FILE] [--robot] [--faults FILE.yaml]
//
// --robot couples the three drives to the simulated robot (the model's forward
// dynamics, with the YAML's sim: section), standing at rest at
// (0, 0, -0.85) m, so that `lindelta_ctrl run --bus IF` is the same run as
// `--bus sim`, over a real kernel bus.
// Runs until SIGINT / SIGTERM. --log writes every frame the drives send and
// receive in candump log format. --faults scripts what goes wrong, by time or
// SYNC count and node (docs/simulated-drives.md); each fault is printed as it
// is applied. The drives behave as the YAML's sim.drive profile says.
// Exit status: 0 stopped by a signal, 2 command line, 3 the config, URDF or
// fault script (file:line: key: what), 1 anything else (the interface).
#include <array>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#ifdef LINDELTA_WITH_PINOCCHIO_ENGINE
#include "lindelta/sim/pinocchio_plant.hpp"
#endif
#include "lindelta/can/bus_log.hpp"
#include "lindelta/can/socketcan_bus.hpp"
#include "lindelta/config/fault_script_file.hpp"
#include "lindelta/config/load.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/sim/drive.hpp"
#include "lindelta/sim/drive_bank.hpp"
#include "lindelta/sim/drive_runner.hpp"
#include "lindelta/sim/rail.hpp"
#include "lindelta/sim/make_plant.hpp"

namespace {

std::atomic<bool> stop{false};
void on_signal(int) { stop = true; }

int usage(std::FILE* out, int status) {
  std::fprintf(out,
               "usage: lindelta_simdrives [--config FILE] [--interface IF] [--log FILE] [--robot] [--faults FILE]\n"
               "  --config FILE     controller YAML (default %s): node ids, encoders, torques, motors\n"
               "  --interface IF    SocketCAN interface (default: bus.interface from the YAML)\n"
               "  --log FILE        write every frame in candump log format\n"
               "  --robot           the drives move the simulated robot instead of bare motors\n"
               "  --faults FILE     a fault script (YAML): what goes wrong, when, on which node\n",
               lindelta::default_config_path);
  return status;
}

struct Args {
  std::string config = lindelta::default_config_path, iface, log_path, faults_path;
  bool robot = false;
};

// The command line into `args`; -1 to go on, else the exit status.
int parse_args(int argc, char** argv, Args& args) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "lindelta_simdrives: %s needs a value\n", a.c_str());
        return false;
      }
      out = argv[++i];
      return true;
    };
    bool ok = true;
    if (a == "--config") ok = value(args.config);
    else if (a == "--interface") ok = value(args.iface);
    else if (a == "--log") ok = value(args.log_path);
    else if (a == "--robot") args.robot = true;
    else if (a == "--faults") ok = value(args.faults_path);
    else if (a == "--help" || a == "-h") return usage(stdout, 0);
    else {
      std::fprintf(stderr, "lindelta_simdrives: unknown argument '%s'\n", a.c_str());
      ok = false;
    }
    if (!ok) return usage(stderr, 2);
  }
  return -1;
}

// The three drives on `bus`, as the config's axes and sim.drive profile say
// (with --robot: geared to the simulated robot standing at d0).
std::vector<std::unique_ptr<lindelta::sim::SimDrive>> make_drives(lindelta::can::Bus& bus, const lindelta::Setup& setup,
                                                                 bool robot, const lindelta::Vec3& d0, const std::string& iface) {
  const auto& profiles = setup.config.sim.drives;
  auto params = robot ? lindelta::sim::robot_drive_params(setup.config.axis, setup.robot, d0, profiles)
                      : lindelta::sim::drive_params(setup.config.axis, setup.robot, profiles);
  // Encoders and switches as configured; the hard stops only where a plant has them (the built-in motors have none).
  lindelta::sim::fit_rails(params, setup.robot, setup.config.sim, setup.config.axis, true);
  std::vector<std::unique_ptr<lindelta::sim::SimDrive>> drives;
  for (const lindelta::sim::DriveParams& p : params) {
    drives.push_back(std::make_unique<lindelta::sim::SimDrive>(bus, p));
    std::printf("lindelta_simdrives: node %d on %s: %.0f counts/rev, rated %.3f N·m, max %.3f N·m, J %.3g kg·m²\n",
                p.node, iface.c_str(), p.counts_per_rev, p.rated_torque, p.max_torque, p.inertia);
  }
  std::fflush(stdout);
  return drives;
}

void print_fault(const std::string& s) {
  std::printf("lindelta_simdrives: fault %s\n", s.c_str());
  std::fflush(stdout);
}

// Until SIGINT / SIGTERM: the drives (and the robot) on the interface.
int run(Args args) {
  const lindelta::Setup setup = lindelta::load_setup(args.config);
  std::vector<lindelta::sim::ScriptedFault> script;
  if (!args.faults_path.empty()) {
    std::array<int, 3> nodes{};
    for (std::size_t i = 0; i < nodes.size(); ++i) nodes[i] = setup.config.axis[i].node_id;
    script = lindelta::load_fault_script(args.faults_path, nodes);
  }
  if (args.iface.empty()) args.iface = setup.config.bus.interface;
  lindelta::can::SocketCanBus socket(args.iface);
  std::unique_ptr<lindelta::can::LoggedBus> logged;
  std::FILE* log = nullptr;
  if (!args.log_path.empty()) {
    log = std::fopen(args.log_path.c_str(), "w");
    if (!log) throw std::runtime_error("cannot write the log file " + args.log_path + ": " + std::strerror(errno));
    logged = std::make_unique<lindelta::can::LoggedBus>(socket);
  }
  lindelta::can::Bus& bus = logged ? static_cast<lindelta::can::Bus&>(*logged) : socket;
  std::unique_ptr<lindelta::sim::Plant> plant;
  lindelta::Vec3 d0 = lindelta::Vec3::Zero();
  if (args.robot) {
    // Where the sliders truly stand: sim.start_position, else IK of (0, 0, -0.85) m.
    d0 = lindelta::sim::start_positions(setup.robot, setup.config.sim, lindelta::Vec3(0.0, 0.0, -0.85));
    plant = lindelta::sim::make_plant(setup.robot, setup.config.sim, setup.config.axis, setup.config.urdf_path);
  }
  const auto drives = make_drives(bus, setup, args.robot, d0, args.iface);
  std::vector<lindelta::sim::SimDrive*> ptrs;
  for (const auto& d : drives) ptrs.push_back(d.get());
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (plant) {
    plant->reset(d0, {ptrs[0], ptrs[1], ptrs[2]});
    std::printf("lindelta_simdrives: driving the simulated robot '%s' from (0, 0, -0.85) m\n", setup.robot.name.c_str());
    std::fflush(stdout);
  }
  lindelta::sim::DriveRunner runner(bus, ptrs, plant.get());
  std::unique_ptr<lindelta::sim::FaultSchedule> faults;
  if (!args.faults_path.empty()) {
    faults = std::make_unique<lindelta::sim::FaultSchedule>(std::move(script), ptrs, args.faults_path);
    runner.set_faults(faults.get(), print_fault);
    std::printf("lindelta_simdrives: fault script %s\n", args.faults_path.c_str());  // then each as it happens
    std::fflush(stdout);
  }
  runner.power_on();
  std::thread t([&] { runner.run(stop); });
  while (!stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (logged) logged->flush(log);
  }
  t.join();
  if (logged) {
    logged->flush(log);
    if (logged->dropped()) std::fprintf(stderr, "lindelta_simdrives: %zu frames not logged (ring full)\n", logged->dropped());
    std::fclose(log);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
#ifdef LINDELTA_WITH_PINOCCHIO_ENGINE
  lindelta::sim::use_pinocchio_engine();  // sim.engine: pinocchio
#endif
  Args args;
  if (const int status = parse_args(argc, argv, args); status >= 0) return status;
  try {
    return run(args);
  } catch (const lindelta::ConfigError& e) {  // the YAML, the URDF or the fault script: file:line: key: what
    std::fprintf(stderr, "lindelta_simdrives: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lindelta_simdrives: %s\n", e.what());
    return 1;
  }
}
