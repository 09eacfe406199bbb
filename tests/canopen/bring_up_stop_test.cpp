// Bring-up, the parts that prepare a stop you can trust: faults found at
// bring-up (refused with 0x603F, or reset with a real rising edge of bit 7),
// the quick stop settings written and read back, and cancellation of every
// blocking wait. Typed fields asserted, not text.
#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "lindelta/canopen/pdo.hpp"
#include "lindelta/canopen/sdo_abort.hpp"
#include "rig.hpp"

using namespace lindelta;
using namespace lindelta::canopen;
using namespace std::chrono_literals;
using lindelta::test::Rig;
using lindelta::test::rig_config;

namespace {

template <class F>
std::optional<BringUpError> error_of(F&& f) {
  try {
    f();
  } catch (const BringUpError& e) {
    return e;
  }
  return std::nullopt;
}

// The idle hook injects a fault into drive `i` once it has booted after the master's reset.
void fault_after_boot(Rig& rig, int i, std::uint16_t code, bool persistent) {
  auto done = std::make_shared<bool>(false);
  rig.hub.set_idle([&rig, i, code, persistent, done] {
    rig.pump();
    if (!*done && rig.drive(i).nmt_state() != NmtState::Unknown) {
      rig.drive(i).inject_fault(code, persistent);
      *done = true;
    }
  });
}

// Expedited SDO downloads the sniffer saw to node:index, in order.
std::vector<std::uint32_t> downloads(Rig& rig, int node, std::uint16_t index) {
  std::vector<std::uint32_t> v;
  can::Frame f;
  while (rig.sniffer.poll(f) == can::RecvStatus::Ok)
    if (f.id == 0x600u + static_cast<std::uint32_t>(node) && (f.data[0] & 0xE2) == 0x22 &&
        (f.data[1] | f.data[2] << 8) == index)
      v.push_back(get_le(&f.data[4], 4));
  return v;
}

}  // namespace

TEST(BringUpFaults, DriveInFaultIsRefusedWith603F) {
  Rig rig(rig_config(DriveMode::Csp));
  fault_after_boot(rig, 1, 0x2310, false);
  const auto e = error_of([&] { rig.master->configure(); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::DriveInFault);
  EXPECT_EQ(e->node(), 2);
  EXPECT_EQ(e->index(), 0x603F);
  EXPECT_EQ(e->value(), 0x2310u);
  EXPECT_EQ(rig.drive(1).state(), Cia402State::Fault);  // nothing was reset
}

TEST(BringUpFaults, ResetAtBringUpWithARisingEdgeAndReported) {
  auto cfg = rig_config(DriveMode::Csp);
  cfg.reset_faults = true;
  Rig rig(cfg);
  fault_after_boot(rig, 1, 0x2310, false);
  rig.master->configure();
  ASSERT_EQ(rig.master->faults_cleared().size(), 1u);
  EXPECT_EQ(rig.master->faults_cleared()[0].node, 2);
  EXPECT_EQ(rig.master->faults_cleared()[0].error_code, 0x2310);
  // Bit 7 clear, then set (the edge), then clear again (and 0 once more before the mode).
  const auto cws = downloads(rig, 2, 0x6040);
  ASSERT_GE(cws.size(), 3u);
  EXPECT_EQ(cws[0] & 0xFFFF, 0x0000u);
  EXPECT_EQ(cws[1] & 0xFFFF, 0x0080u);
  EXPECT_EQ(cws[2] & 0xFFFF, 0x0000u);
  for (int i : {0, 2}) EXPECT_TRUE(downloads(rig, i + 1, 0x6040).size() <= 1u);  // only the mode's 0x0000
  rig.master->start();
  EXPECT_EQ(rig.drive(1).state(), Cia402State::SwitchOnDisabled);
  EXPECT_GE(rig.enable_all(), 0);
}

TEST(BringUpFaults, FaultThatStaysFailsTheReset) {
  auto cfg = rig_config(DriveMode::Csp);
  cfg.reset_faults = true;
  Rig rig(cfg);
  fault_after_boot(rig, 2, 0x4310, true);
  const can::Nanos t0 = rig.hub.now();
  const auto e = error_of([&] { rig.master->configure(); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::FaultResetFailed);
  EXPECT_EQ(e->node(), 3);
  EXPECT_EQ(e->index(), 0x603F);
  EXPECT_EQ(e->value(), 0x4310u);
  EXPECT_GE(rig.hub.now() - t0, 500ms);  // fault_reset_timeout
  EXPECT_TRUE(rig.master->faults_cleared().empty());
}

TEST(BringUpStop, QuickStopOptionCodeRefused) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.drive(2).inject_sdo_abort(0x605A, 0, abort_code::value_too_high, true);
  const auto e = error_of([&] { rig.master->configure(); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::QuickStopRefused);
  EXPECT_EQ(e->node(), 3);
  EXPECT_EQ(e->index(), 0x605A);
  EXPECT_EQ(e->value(), abort_code::value_too_high);
}

TEST(BringUpStop, QuickStopOptionCodeThatDoesNotReadBack) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.hub.set_idle([&] {
    rig.drive(0).write(0x605A, 0, 2);  // a drive that accepts 6 and keeps 2
    rig.pump();
  });
  const auto e = error_of([&] { rig.master->configure(); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::QuickStopRefused);
  EXPECT_EQ(e->node(), 1);
  EXPECT_EQ(e->index(), 0x605A);
  EXPECT_EQ(e->value(), 2u);
}

TEST(BringUpStop, QuickStopDecelerationRefused) {
  auto cfg = rig_config(DriveMode::Csp);
  cfg.quick_stop.deceleration = 20;  // m/s²
  Rig rig(cfg);
  rig.drive(0).inject_sdo_abort(0x6085, 0, abort_code::value_too_high, true);
  const auto e = error_of([&] { rig.master->configure(); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::QuickStopRefused);
  EXPECT_EQ(e->node(), 1);
  EXPECT_EQ(e->index(), 0x6085);
  EXPECT_EQ(e->value(), abort_code::value_too_high);
}

TEST(BringUpStop, QuickStopOptionLeftAloneWhenNotConfigured) {
  auto cfg = rig_config(DriveMode::Csp);
  cfg.quick_stop.option_code.reset();
  Rig rig(cfg);
  rig.drive(0).write(0x605A, 0, 1);
  rig.master->configure();
  EXPECT_TRUE(downloads(rig, 1, 0x605A).empty());
}

// ---------------------------------------------------------------- cancellation

namespace {

// Raises the flag from the idle hook (as a signal handler would, between two
// waits): `after` past the first frame the sniffer sees that `seen` accepts, or
// at bus time `after` if `seen` is empty.
struct CancelAt {
  std::atomic<bool> flag{false};
  can::Nanos due{-1}, raised{-1};
  std::function<bool(const can::Frame&)> seen;
  void arm(Rig& rig, can::Nanos after, std::function<bool(const can::Frame&)> when = {}) {
    seen = std::move(when);
    if (!seen) due = after;
    rig.master->set_cancel(&flag);
    rig.hub.set_idle([this, &rig, after] {
      rig.pump();
      can::Frame f;
      while (due.count() < 0 && rig.sniffer.poll(f) == can::RecvStatus::Ok)
        if (seen(f)) due = rig.hub.now() + after;
      if (raised.count() < 0 && due.count() >= 0 && rig.hub.now() >= due) {
        flag = true;
        raised = rig.hub.now();
      }
    });
  }
};

bool sdo_to(const can::Frame& f, int node, std::uint16_t index) {
  return f.id == 0x600u + static_cast<std::uint32_t>(node) && (f.data[1] | f.data[2] << 8) == index;
}

}  // namespace

TEST(BringUpCancel, DuringTheBootWait) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.drive(2).set_boots(false);  // the master would wait 5 s
  CancelAt c;
  c.arm(rig, 300ms);
  const auto e = error_of([&] { rig.master->configure(); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::Cancelled);
  EXPECT_LE(rig.hub.now() - c.raised, 10ms);
}

TEST(BringUpCancel, DuringAnSdoWaitTheTransferIsAborted) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.drive(1).set_sdo_delay(400ms);
  CancelAt c;
  c.arm(rig, 50ms, [](const can::Frame& f) { return sdo_to(f, 2, 0x1000); });  // node 2's first answer is due
  const auto e = error_of([&] { rig.master->configure(); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::Cancelled);
  EXPECT_EQ(e->node(), 2);
  EXPECT_EQ(e->index(), 0x1000);
  EXPECT_LE(rig.hub.now() - c.raised, 2ms);
  bool abort_sent = false;
  can::Frame f;
  while (rig.sniffer.poll(f) == can::RecvStatus::Ok) abort_sent |= f.id == 0x602 && f.data[0] == 0x80;
  ASSERT_GE(c.raised.count(), 0);
  EXPECT_TRUE(abort_sent);  // the drive is not left in the middle of a transfer
}

TEST(BringUpCancel, DuringTheModeConfirmation) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.drive(0).set_mode_display_stuck(true);  // the master would poll 0x6061 for 1 s
  CancelAt c;
  c.arm(rig, 300ms, [](const can::Frame& f) { return sdo_to(f, 1, 0x6060); });
  const auto e = error_of([&] { rig.master->configure(); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::Cancelled);
  EXPECT_EQ(e->node(), 1);
  EXPECT_LE(rig.hub.now() - c.raised, 10ms);
}

TEST(BringUpCancel, DuringTheWaitForOperational) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.master->configure();
  rig.drive(0).set_heartbeat(false);
  CancelAt c;
  c.arm(rig, rig.hub.now() + 1s);
  const auto e = error_of([&] { rig.master->start(); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::Cancelled);
  EXPECT_LE(rig.hub.now() - c.raised, 10ms);
}

TEST(BringUpCancel, AlreadyRaisedSendsNothingAndReleaseStillWorks) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  std::atomic<bool> flag{true};
  rig.master->set_cancel(&flag);
  const std::size_t sent = rig.master_ep.sent();
  const auto e = error_of([&] { rig.master->configure(); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure(), BringUpFailure::Cancelled);
  EXPECT_EQ(rig.master_ep.sent(), sent);
  const auto e2 = error_of([&] { rig.master->sdo_read_u32(1, 0x1000, 0); });
  ASSERT_TRUE(e2);
  EXPECT_EQ(e2->failure(), BringUpFailure::Cancelled);
  // Leaving the bus is never cancelled: the stop must not be cut short.
  EXPECT_TRUE(rig.master->release().ok());
  std::uint32_t v = 1;
  ASSERT_EQ(rig.drive(0).read(0x1016, 1, v), 0u);
  EXPECT_EQ(v, 0u);
}
