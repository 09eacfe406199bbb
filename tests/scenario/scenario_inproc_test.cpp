// The integration scenario on the in-process bus: the same checks as the vcan
// test (tests/vcan/vcan_test.cpp), on every host and in every build.
#include "scenario.hpp"

using namespace lindelta;
using lindelta::canopen::DriveMode;

namespace {

class InProcEnv : public test::Env {
 public:
  InProcEnv() {
    for (int n = 1; n <= 3; ++n) {
      eps_[n - 1] = &hub_.endpoint("drive");
      drives_[n - 1] = std::make_unique<sim::SimDrive>(*eps_[n - 1], test::rig_drive(n));
      drives_[n - 1]->power_on(hub_.now());
    }
    hub_.set_idle([this] {
      for (auto& d : drives_) d->process(hub_.now());
    });
  }
  can::Bus& master_bus() override { return master_; }
  can::Bus& sniffer() override { return sniffer_; }
  can::Nanos now() override { return hub_.now(); }
  void after_write() override {
    for (auto& d : drives_) d->process(hub_.now());
    for (auto& d : drives_) d->step_motor(1e-3);
    hub_.advance(std::chrono::milliseconds(1));
    for (auto& d : drives_) d->tick(hub_.now());
  }

 private:
  can::InProcBus hub_;
  can::InProcEndpoint& master_ = hub_.endpoint("master");
  can::InProcEndpoint& sniffer_ = hub_.endpoint("sniffer");
  std::array<can::InProcEndpoint*, 3> eps_{};
  std::array<std::unique_ptr<sim::SimDrive>, 3> drives_;
};

}  // namespace

TEST(Scenario, InProcCsp1000Cycles) {
  InProcEnv env;
  test::run_scenario(env, DriveMode::Csp, 1000);
}

TEST(Scenario, InProcCst1000Cycles) {
  InProcEnv env;
  test::run_scenario(env, DriveMode::Cst, 1000);
}
