// Test rig: a CANopen master and three simulated drives on the in-process bus,
// with a sniffer endpoint that sees every frame. Set-up runs single-threaded:
// the bus's idle hook lets the drives answer while the master waits.
#pragma once
#include <memory>
#include <vector>

#include "lindelta/can/inproc_bus.hpp"
#include "lindelta/canopen/master.hpp"
#include "lindelta/sim/drive.hpp"

namespace lindelta::test {

inline canopen::MasterConfig rig_config(canopen::DriveMode mode, int drives = 3) {
  canopen::MasterConfig c;
  c.mode = mode;
  c.cycle_rate = 1000;
  for (int i = 0; i < drives; ++i) {
    canopen::AxisConfig a;
    a.node_id = i + 1;
    a.counts_per_rev = 131072;
    a.polarity = i == 1 ? -1 : 1;
    a.home_offset = 0.01 * i;
    a.rated_torque = 1.27;
    a.max_torque = 3.0;
    a.pulley_radius = 0.02;
    c.axes.push_back(a);
  }
  return c;
}

// The master's tests run against the strict drive: realistic boot, SDO and
// mode-switch times, and every rule a commercial servo enforces.
inline sim::DriveParams rig_drive(int node, const sim::DriveProfile& profile = sim::DriveProfile::strict()) {
  sim::DriveParams p;
  p.node = static_cast<std::uint8_t>(node);
  p.profile = profile;
  return p;
}

struct Rig {
  can::InProcBus hub;
  can::InProcEndpoint& master_ep;
  can::InProcEndpoint& sniffer;
  std::vector<can::InProcEndpoint*> drive_ep;
  std::vector<std::unique_ptr<sim::SimDrive>> drives;
  std::unique_ptr<canopen::Master> master;
  double period = 1e-3;
  can::Nanos last_step{0};

  explicit Rig(canopen::MasterConfig cfg, std::vector<sim::DriveParams> params = {})
      : master_ep(hub.endpoint("master")), sniffer(hub.endpoint("sniffer")) {
    if (params.empty())
      for (const auto& a : cfg.axes) params.push_back(rig_drive(a.node_id));
    for (const auto& p : params) {
      drive_ep.push_back(&hub.endpoint("drive" + std::to_string(p.node)));
      drives.push_back(std::make_unique<sim::SimDrive>(*drive_ep.back(), p));
    }
    period = 1.0 / cfg.cycle_rate;
    master = std::make_unique<canopen::Master>(master_ep, std::move(cfg));
    hub.set_idle([this] { pump(); });
    for (auto& d : drives) d->power_on(hub.now());
  }

  sim::SimDrive& drive(int i) { return *drives[static_cast<std::size_t>(i)]; }
  canopen::DriveProxy& proxy(int i) { return master->drive(static_cast<std::size_t>(i)); }

  void pump() {
    for (auto& d : drives) d->process(hub.now());
  }
  void drain_sniffer() {
    can::Frame f;
    while (sniffer.poll(f) == can::RecvStatus::Ok) {}
  }
  void bring_up() {
    master->configure();
    master->start();
    drain_sniffer();
  }
  // One control cycle: read, setpoints, write (RPDOs + SYNC); the drives answer,
  // their motors run for one period, and time moves on.
  template <class F>
  void cycle(F&& setpoints) {
    const can::Nanos now = hub.now();
    master->read(now);
    setpoints();
    master->write(now);
    pump();
    for (auto& d : drives) d->step_motor(period);
    hub.advance(can::Nanos{static_cast<long long>(period * 1e9)});
    for (auto& d : drives) d->tick(hub.now());
  }
  void cycle() { cycle([] {}); }
  // Cycles until every drive is enabled (or n cycles passed); returns the cycles used.
  int enable_all(int n = 20) {
    for (std::size_t i = 0; i < master->size(); ++i) master->drive(i).request_enable();
    for (int k = 0; k < n; ++k) {
      bool all = true;
      for (std::size_t i = 0; i < master->size(); ++i) all = all && master->drive(i).enabled();
      if (all) return k;
      cycle();
    }
    return -1;
  }
};

}  // namespace lindelta::test
