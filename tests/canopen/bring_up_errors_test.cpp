// Every way bring-up fails, each against a drive told to misbehave, asserting
// the typed fields of the error (failure, node, object, value), not its text.
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <utility>

#include "lindelta/canopen/sdo_abort.hpp"
#include "rig.hpp"
#include "scripted_node.hpp"

using namespace lindelta;
using namespace lindelta::canopen;
using namespace std::chrono_literals;
using lindelta::test::Rig;
using lindelta::test::rig_config;

namespace {

template <class E = BringUpError, class F>
std::optional<E> error_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e;
  }
  return std::nullopt;
}

std::optional<BringUpError> configure_error(Rig& rig) { return error_of([&] { rig.master->configure(); }); }

std::vector<sim::DriveParams> three_drives() { return {test::rig_drive(1), test::rig_drive(2), test::rig_drive(3)}; }

}  // namespace

TEST(BringUpErrors, SdoAbortCarriesNodeObjectAndAbortCode) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.drive(1).inject_sdo_abort(0x6076, 0, abort_code::no_object);
  const auto e = configure_error(rig);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::SdoFailed);
  EXPECT_EQ(e->node(), 2);
  EXPECT_EQ(e->index(), 0x6076);
  EXPECT_EQ(e->subindex(), 0);
  EXPECT_EQ(e->value(), abort_code::no_object);
  ASSERT_NE(e->sdo(), nullptr);
  EXPECT_EQ(e->sdo()->failure(), SdoFailure::AbortedByDrive);
  EXPECT_EQ(e->sdo()->direction(), SdoDirection::Upload);
  EXPECT_EQ(e->sdo()->abort_code(), abort_code::no_object);
  EXPECT_EQ(e->sdo()->node(), 2);
  // The text says the same for a person.
  EXPECT_NE(std::string(e->what()).find("node 2: SDO upload 0x6076:00 (motor rated torque): aborted by the drive with "
                                        "0x06020000 (object does not exist"),
            std::string::npos)
      << e->what();
}

TEST(BringUpErrors, SdoTimeoutAfterTheConfiguredTime) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.drive(2).set_sdo_delay(800ms);  // later than the 500 ms default
  const can::Nanos t0 = rig.hub.now();
  const auto e = configure_error(rig);
  ASSERT_TRUE(e && e->sdo());
  EXPECT_EQ(e->failure(), BringUpFailure::SdoFailed);
  EXPECT_EQ(e->node(), 3);
  EXPECT_EQ(e->index(), 0x1000);
  EXPECT_EQ(e->sdo()->failure(), SdoFailure::Timeout);
  EXPECT_EQ(e->sdo()->abort_code(), abort_code::timeout);  // what the master sent the drive
  EXPECT_GE(rig.hub.now() - t0, 500ms);
}

TEST(BringUpErrors, LateSdoAnswersWithinTheTimeoutAreFine) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.drive(0).set_sdo_delay(120ms);  // ros2_canopen #194: drives do answer this late
  EXPECT_NO_THROW(rig.bring_up());
}

TEST(BringUpErrors, NodeThatNeverBoots) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.drive(2).set_boots(false);
  const can::Nanos t0 = rig.hub.now();
  const auto e = configure_error(rig);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::NoBootUp);
  EXPECT_EQ(e->node(), 3);
  EXPECT_GE(rig.hub.now() - t0, 5s);
}

TEST(BringUpErrors, DeviceTypeThatIsNotCia402) {
  auto cfg = rig_config(DriveMode::Csp);
  Rig rig(cfg, {test::rig_drive(2), test::rig_drive(3)});
  test::ScriptedNode io(rig.hub.endpoint("node1"), 1);
  io.od[{0x1000, 0}] = 0x00000191;  // CiA 401 generic I/O
  rig.hub.set_idle([&] {
    rig.pump();
    io.process();
  });
  const auto e = configure_error(rig);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::DeviceTypeMismatch);
  EXPECT_EQ(e->node(), 1);
  EXPECT_EQ(e->index(), 0x1000);
  EXPECT_EQ(e->value(), 0x191u);
}

TEST(BringUpErrors, IdentityThatIsNotTheConfiguredOne) {
  auto cfg = rig_config(DriveMode::Csp);
  cfg.axes[1].identity.vendor_id = 0x004C4454;  // the simulated drive's: accepted
  cfg.axes[1].identity.product_code = 0x402;
  cfg.axes[2].identity.serial = 7;              // the drive says 3
  Rig rig(cfg);
  const auto e = configure_error(rig);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::IdentityMismatch);
  EXPECT_EQ(e->node(), 3);
  EXPECT_EQ(e->index(), 0x1018);
  EXPECT_EQ(e->subindex(), 4);
  EXPECT_EQ(e->value(), 3u);
}

TEST(BringUpErrors, RefusedMode) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.drive(0).refuse_mode(8);
  const auto e = configure_error(rig);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::ModeRefused);
  EXPECT_EQ(e->node(), 1);
  EXPECT_EQ(e->index(), 0x6060);
  EXPECT_EQ(e->value(), abort_code::bad_value);
}

TEST(BringUpErrors, UnsupportedModeCheckedAgainst6502) {
  auto params = three_drives();
  params[1].supported_modes = supported_mode_bit(mode_csp);
  Rig rig(rig_config(DriveMode::Cst), params);
  const auto e = configure_error(rig);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::ModeUnsupported);
  EXPECT_EQ(e->node(), 2);
  EXPECT_EQ(e->index(), 0x6502);
  EXPECT_EQ(e->value(), supported_mode_bit(mode_csp));
}

TEST(BringUpErrors, ModeNotConfirmedBy6061) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.drive(1).set_mode_display_stuck(true);
  const auto e = configure_error(rig);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::ModeNotConfirmed);
  EXPECT_EQ(e->node(), 2);
  EXPECT_EQ(e->index(), 0x6061);
  EXPECT_EQ(e->value(), 0u);  // what 0x6061 still showed
}

TEST(BringUpErrors, RatedTorqueMismatch) {
  auto params = three_drives();
  params[0].rated_torque = 2.39;
  Rig rig(rig_config(DriveMode::Csp), params);
  const auto e = configure_error(rig);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::RatedTorqueMismatch);
  EXPECT_EQ(e->node(), 1);
  EXPECT_EQ(e->index(), 0x6076);
  EXPECT_EQ(e->value(), 2390u);
}

TEST(BringUpErrors, ReadOnlyMappingToleratedWhenItIsTheRightOne) {
  auto params = three_drives();
  for (auto& p : params) p.fixed_mapping = 8;  // factory mapping = lindelta's CSP mapping
  Rig rig(rig_config(DriveMode::Csp), params);
  for (int i = 0; i < 3; ++i) rig.drive(i).set_mapping_read_only(true);
  EXPECT_NO_THROW(rig.bring_up());
  EXPECT_GE(rig.enable_all(), 0);
}

TEST(BringUpErrors, ReadOnlyMappingThatDiffersIsRefused) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.drive(0).set_mapping_read_only(true);  // still the drive's default mapping
  const auto e = configure_error(rig);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::PdoMappingRefused);
  EXPECT_EQ(e->node(), 1);
  EXPECT_EQ(e->index(), 0x1600);
  EXPECT_EQ(e->value(), abort_code::read_only);
}

TEST(BringUpErrors, InterpolationPeriodInTheDrivesFixedUnit) {
  auto cfg = rig_config(DriveMode::Csp);
  cfg.cycle_rate = 400;  // 2.5 ms: the master would say 25 x 10^-4 s
  Rig rig(cfg);
  for (int i = 0; i < 3; ++i) rig.drive(i).inject_sdo_abort(0x60C2, 2, abort_code::read_only, true);  // fixed at -3
  const auto e = configure_error(rig);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::InterpolationPeriodRefused);
  EXPECT_EQ(e->node(), 1);
  EXPECT_EQ(e->index(), 0x60C2);
  EXPECT_EQ(e->subindex(), 2);
  EXPECT_EQ(static_cast<std::int8_t>(e->value()), -3);
  auto cfg2 = rig_config(DriveMode::Csp);
  cfg2.cycle_rate = 500;  // 2 ms = 2 x 10^-3 s: fine in the drive's unit
  Rig ok(cfg2);
  for (int i = 0; i < 3; ++i) ok.drive(i).inject_sdo_abort(0x60C2, 2, abort_code::read_only, true);
  EXPECT_NO_THROW(ok.bring_up());
  std::uint32_t v = 0;
  ASSERT_EQ(ok.drive(0).read(0x60C2, 1, v), 0u);
  EXPECT_EQ(v, 2u);
}

TEST(BringUpErrors, PeriodThatNo60C2CanExpress) {
  auto cfg = rig_config(DriveMode::Csp, 1);
  cfg.cycle_rate = 3000;  // 333.33 µs
  Rig rig(cfg);
  const auto e = configure_error(rig);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::InterpolationPeriodRefused);
  EXPECT_EQ(e->index(), 0x60C2);
  EXPECT_EQ(e->subindex(), 1);
}

TEST(BringUpErrors, PowerOnBootUpCrossingTheResetIsSurvived) {
  Rig rig(rig_config(DriveMode::Csp));
  // The drives' power-on boot-ups go out before they see the master's reset, so the
  // master first hears a boot-up that the reset then makes stale.
  rig.hub.set_idle([&] {
    for (auto& d : rig.drives) d->tick(rig.hub.now());
    for (auto& d : rig.drives) d->process(rig.hub.now());
  });
  rig.hub.advance(20ms);
  EXPECT_NO_THROW(rig.bring_up());
  EXPECT_GE(rig.enable_all(), 0);
}

TEST(BringUpErrors, NodeThatKeepsRebooting) {
  auto cfg = rig_config(DriveMode::Csp);
  // An SDO to a rebooting drive goes unanswered until its boot-up (1 s here):
  // with a shorter SDO timeout the master would report that timeout instead.
  cfg.bus.sdo_timeout = 2.0;
  Rig rig(cfg);
  int idles = 0;
  rig.hub.set_idle([&] {
    rig.pump();
    // Once booted, it reboots again after a few SDO exchanges.
    if (rig.drive(1).nmt_state() == NmtState::Unknown) idles = 0;
    else if (++idles == 25) rig.drive(1).power_on(rig.hub.now());
  });
  const auto e = configure_error(rig);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::RebootedDuringConfiguration);
  EXPECT_EQ(e->node(), 2);
  EXPECT_EQ(e->value(), 3u);  // attempts
}

TEST(BringUpErrors, NoHeartbeatInOperationalAfterStart) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.master->configure();
  rig.drive(1).set_heartbeat(false);
  const auto e = error_of([&] { rig.master->start(); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::NotOperational);
  EXPECT_EQ(e->node(), 2);
  EXPECT_NE(e->value(), static_cast<std::uint32_t>(NmtState::Operational));
  EXPECT_EQ(e->value(), static_cast<std::uint32_t>(rig.proxy(1).nmt_state()));
}

TEST(BringUpErrors, BusThatRefusesEverySend) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.master_ep.fail_next_sends(1 << 30);
  const auto e = configure_error(rig);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::BusFailure);
  EXPECT_EQ(e->node(), 0);
}

// The public SDO helpers throw SdoError with the same fields.
TEST(SdoErrors, AbortTimeoutLengthAndBadAnswerAreTyped) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  auto e = error_of<SdoError>([&] { rig.master->sdo_read_u32(2, 0x2345, 7); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), SdoFailure::AbortedByDrive);
  EXPECT_EQ(e->node(), 2);
  EXPECT_EQ(e->index(), 0x2345);
  EXPECT_EQ(e->subindex(), 7);
  EXPECT_EQ(e->abort_code(), abort_code::no_object);
  e = error_of<SdoError>([&] { rig.master->sdo_write(1, 0x1000, 0, 5, 4); });  // constant
  ASSERT_TRUE(e);
  EXPECT_EQ(e->direction(), SdoDirection::Download);
  EXPECT_EQ(e->abort_code(), abort_code::read_only);
  EXPECT_EQ(rig.master->sdo_try_write(1, 0x1000, 0, 5, 4), abort_code::read_only);  // the same, returned
  e = error_of<SdoError>([&] { rig.master->sdo_read_u32(3, 0x1008, 0); });  // a 32-byte string
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), SdoFailure::BadLength);
  EXPECT_EQ(rig.master->sdo_upload(3, 0x1008, 0).size(), 32u);
  rig.drive(0).set_sdo_delay(600ms);
  e = error_of<SdoError>([&] { rig.master->sdo_read_u32(1, 0x6041, 0); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), SdoFailure::Timeout);
  rig.drive(0).set_sdo_delay(0ms);
  // An answer the master cannot accept (no such command specifier) is aborted. And
  // the drive's own answer to that request, coming late, does not pass for the
  // next one's (another object: ignored; the next transfer gets its own answer).
  bool once = true;
  rig.hub.set_idle([&] {
    if (std::exchange(once, false))
      rig.master_ep.deliver(can::make_frame(0x582, 8, {0xE0, 0x41, 0x60, 0x00, 0x00, 0x00, 0x00, 0x00}));
    rig.pump();
  });
  e = error_of<SdoError>([&] { rig.master->sdo_read_u32(2, 0x6041, 0); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), SdoFailure::BadAnswer);
  EXPECT_EQ(e->abort_code(), abort_code::bad_command);
  // (the drive answers the aborted request 5 ms late, during the next transfer)
  EXPECT_EQ(rig.master->sdo_read_u32(2, 0x1000, 0), 0x00020192u);
  rig.master_ep.fail_next_sends(1 << 30);
  e = error_of<SdoError>([&] { rig.master->sdo_read_u32(2, 0x6041, 0); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), SdoFailure::SendFailed);
  rig.master_ep.fail_next_sends(0);
  EXPECT_EQ(rig.master->sdo_read_u32(2, 0x1000, 0), 0x00020192u);  // and then it works again
}
