// The simulated drives stop the simulated robot like servos (issue 9 item 3):
// under gravity, a quick stop decelerates on 0x6085 to standstill and holds the
// position, then follows 0x605A; a disabled axis is held by its brake. The
// robot is the reference one (config/lindelta.yaml), moved in CSP by the
// CANopen master over the in-process bus, with the model's torque feedforward.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

#include "lindelta/can/inproc_bus.hpp"
#include "lindelta/canopen/master.hpp"
#include "lindelta/config/load.hpp"
#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/sim/drive_bank.hpp"
#include "lindelta/sim/make_plant.hpp"

using namespace lindelta;
using namespace lindelta::canopen;

namespace {

constexpr double kT = 1e-3;  // cycle [s]

struct RobotBench {
  Setup setup = load_setup(std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml");
  can::InProcBus hub;
  can::InProcEndpoint& ep = hub.endpoint("master");
  Vec3 d0, dir;  // start, and the direction the sliders move in (downhill: gravity helps)
  std::unique_ptr<sim::DriveBank> bank;
  std::unique_ptr<sim::Plant> plant;
  std::unique_ptr<Master> master;
  Data data;
  double s = 0, v = 0;  // commanded travel along dir [m] and its rate [m/s]

  explicit RobotBench(const std::function<void(sim::DriveParams&)>& tweak = {}) {
    EXPECT_EQ(inverse_kinematics(setup.robot, data, Vec3(0, 0, -0.85)), Status::Ok);
    d0 = data.d;
    joint_state(setup.robot, data, d0, Vec3::Zero());
    joint_terms(setup.robot, data);
    for (int i = 0; i < 3; ++i) dir[i] = data.G[i] > 0 ? -1.0 : 1.0;
    auto params = sim::robot_drive_params(setup.config.axis, setup.robot, d0);
    for (auto& p : params)
      if (tweak) tweak(p);
    bank = std::make_unique<sim::DriveBank>(hub, params);
    plant = sim::make_plant(setup.robot, setup.config.sim, setup.config.axis, setup.config.urdf_path);
    plant->reset(d0, drives());
    bank->power_on();
    canopen::MasterConfig mc = master_config(setup.config);
    mc.quick_stop.option_code.reset();  // the drive's own 0x605A is under test: the master leaves it
    master = std::make_unique<Master>(ep, std::move(mc));
    master->configure();
    master->start();
  }
  std::array<sim::SimDrive*, 3> drives() { return {&(*bank)[0], &(*bank)[1], &(*bank)[2]}; }
  sim::SimDrive& drive(int i) { return (*bank)[static_cast<std::size_t>(i)]; }

  // One cycle; while `moving`, the setpoint runs on at speed v along dir with
  // the model's feedforward M d̈ + c + G.
  void cycle(bool moving) {
    const can::Nanos now = hub.now();
    master->read(now);
    if (moving) {
      s += v * kT;
      const Vec3 d = d0 + s * dir, dd = v * dir;
      joint_state(setup.robot, data, d, dd);
      joint_terms(setup.robot, data);
      const Vec3 tau = data.c + data.G;
      for (int i = 0; i < 3; ++i) master->drive(static_cast<std::size_t>(i)).set_position(d[i], tau[i]);
    }
    master->write(now);
    bank->process(now);
    ASSERT_EQ(plant->step(drives(), kT), Status::Ok);
    hub.advance(std::chrono::milliseconds(1));
  }
  // Enabled, then moving downhill at `speed` for `seconds`.
  void run_at(double speed, double seconds) {
    for (std::size_t i = 0; i < 3; ++i) master->drive(i).request_enable();
    for (int k = 0; k < 50 && !master->all_enabled(); ++k) cycle(false);
    ASSERT_TRUE(master->all_enabled()) << master->reason();
    for (int k = 0; k < static_cast<int>(seconds / kT); ++k) {
      v = speed * std::min(1.0, k * kT / 0.1);  // 0.1 s ramp up
      cycle(true);
    }
  }
  double max_speed() const { return plant->dd().cwiseAbs().maxCoeff(); }
};

double rad_per_s2(double slider_m_per_s2, double r) { return slider_m_per_s2 / r; }

}  // namespace

// Quick stop with 0x605A = 6 (quick-stop ramp, stay in Quick stop active):
// the sliders decelerate on the 0x6085 ramp, stand still within the expected
// stop time, and are held there, against gravity, by the drives.
TEST(SimStop, QuickStopRampsToStandstillAndHoldsAgainstGravity) {
  const double decel = 5.0;  // [m/s²] slider
  RobotBench b([&](sim::DriveParams& p) {
    p.profile.quick_stop_option = 6;
    p.profile.quick_stop_deceleration = rad_per_s2(decel, 0.031);
  });
  b.run_at(0.3, 0.4);
  ASSERT_NEAR(b.plant->dd().dot(b.dir) / 3, 0.3, 0.01);
  for (std::size_t i = 0; i < 3; ++i) b.master->drive(i).request_quick_stop();
  const double stop_time = 0.3 / decel;  // 60 ms on the ramp
  double at_half = 0;
  int last_moving = 0;  // the last cycle with a slider faster than 0.1 mm/s
  for (int k = 0; k < 300; ++k) {
    b.cycle(false);
    if (k == static_cast<int>(stop_time / 2 / kT)) at_half = b.max_speed();
    if (b.max_speed() >= 1e-4) last_moving = k;
  }
  // The ramp, not a brake: half the speed gone at half the time.
  EXPECT_NEAR(at_half, 0.15, 0.03);
  EXPECT_GT(last_moving * kT, stop_time * 0.9);
  EXPECT_LT(last_moving * kT, stop_time + 0.05) << "standstill (< 0.1 mm/s) only after " << last_moving * kT << " s";
  for (int i = 0; i < 3; ++i) EXPECT_EQ(b.drive(i).state(), Cia402State::QuickStopActive);
  const Vec3 held = b.plant->d();
  for (int j = 0; j < 1000; ++j) {
    b.cycle(false);
    ASSERT_LT(b.max_speed(), 1e-4) << "after " << j << " ms of holding";
  }
  EXPECT_LT((b.plant->d() - held).cwiseAbs().maxCoeff(), 1e-4);
  for (int i = 0; i < 3; ++i) {
    EXPECT_FALSE(b.drive(i).brake_engaged());
    EXPECT_GT(std::fabs(b.drive(i).applied_torque()), 0.05) << "axis " << i + 1 << " carries its load";
  }
}

// 0x605A = 2 (the default): the same ramp, then Switch on disabled with the
// brake holding; the sliders move less than 0.1 mm from then on, also when the
// brake needs 100 ms to close (the drive holds the position until it has).
TEST(SimStop, QuickStopThenSwitchOnDisabledHeldByTheBrake) {
  for (double delay : {0.0, 0.1}) {
    RobotBench b([&](sim::DriveParams& p) {
      p.profile.quick_stop_deceleration = rad_per_s2(5.0, 0.031);
      p.profile.brake_engage_delay = delay;
    });
    b.run_at(0.3, 0.4);
    for (std::size_t i = 0; i < 3; ++i) b.master->drive(i).request_quick_stop();
    int k = 0;
    for (; k < 500 && b.drive(0).state() != Cia402State::SwitchOnDisabled; ++k) b.cycle(false);
    EXPECT_LT(k * kT, 0.06 + 0.05) << "delay " << delay;
    EXPECT_LT(b.max_speed(), 1e-3);
    const Vec3 disabled_at = b.plant->d();
    bool braked_late = false;
    for (int j = 0; j < 1000; ++j) {
      b.cycle(false);
      if (j * kT < delay - 2 * kT) braked_late = braked_late || b.drive(0).brake_engaged();
    }
    EXPECT_FALSE(braked_late) << "the brake needs its delay";
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(b.drive(i).state(), Cia402State::SwitchOnDisabled);
      EXPECT_TRUE(b.drive(i).brake_engaged());
      EXPECT_EQ(b.drive(i).applied_torque(), 0.0);
    }
    EXPECT_LT((b.plant->d() - disabled_at).cwiseAbs().maxCoeff(), 1e-4) << "delay " << delay;
    EXPECT_EQ(b.max_speed(), 0.0);
  }
}

// 0x605A = 0: disable drive function. No ramp: the drive lets go at once, and
// the sliders run on (under gravity, faster) until the brake closes.
TEST(SimStop, QuickStopOptionZeroCoastsUntilTheBrakeCloses) {
  RobotBench b([&](sim::DriveParams& p) {
    p.profile.quick_stop_option = 0;
    p.profile.brake_engage_delay = 0.05;
  });
  b.run_at(0.3, 0.4);
  const Vec3 before = b.plant->d();
  for (std::size_t i = 0; i < 3; ++i) b.master->drive(i).request_quick_stop();
  b.cycle(false);
  b.cycle(false);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(b.drive(i).state(), Cia402State::SwitchOnDisabled);
    EXPECT_EQ(b.drive(i).applied_torque(), 0.0);
  }
  for (int j = 0; j < 100; ++j) b.cycle(false);
  // ≥ 0.3 m/s for the 50 ms delay: at least 15 mm; then held.
  EXPECT_GT((b.plant->d() - before).dot(b.dir) / 3, 0.015);
  EXPECT_EQ(b.max_speed(), 0.0);
}

// A fault reaction (0x605E = 2) under gravity: the quick-stop ramp to
// standstill, then Fault, the brake holding.
TEST(SimStop, FaultReactionRampsThenFaultHeldByTheBrake) {
  RobotBench b([&](sim::DriveParams& p) { p.profile.quick_stop_deceleration = rad_per_s2(5.0, 0.031); });
  b.run_at(0.3, 0.4);
  for (int i = 0; i < 3; ++i) b.drive(i).inject_fault(0x2310);
  for (std::size_t i = 0; i < 3; ++i) b.master->drive(i).request_quick_stop();
  int k = 0;
  for (; k < 500 && b.drive(0).state() != Cia402State::Fault; ++k) {
    b.cycle(false);
    if (k == 30) {
      EXPECT_NEAR(b.max_speed(), 0.15, 0.04);  // on the ramp
    }
  }
  EXPECT_LT(k * kT, 0.11);
  const Vec3 at_fault = b.plant->d();
  for (int j = 0; j < 500; ++j) b.cycle(false);
  EXPECT_LT((b.plant->d() - at_fault).cwiseAbs().maxCoeff(), 1e-4);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(b.drive(i).brake_engaged());
}

// A shutdown at standstill (the end of a run): held, brake on, no sinking.
TEST(SimStop, DisabledAtStandstillDoesNotSink) {
  RobotBench b([&](sim::DriveParams& p) { p.profile.brake_engage_delay = 0.08; });
  b.run_at(0.0, 0.3);  // enabled, holding d0
  const Vec3 start = b.plant->d();
  for (std::size_t i = 0; i < 3; ++i) b.master->drive(i).request_disable();
  for (int j = 0; j < 1000; ++j) b.cycle(false);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(b.drive(i).state(), Cia402State::ReadyToSwitchOn);
    EXPECT_TRUE(b.drive(i).brake_engaged());
  }
  EXPECT_LT((b.plant->d() - start).cwiseAbs().maxCoeff(), 1e-4);
}
