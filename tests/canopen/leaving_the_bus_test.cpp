// Leaving the bus cleanly: release() puts back every drive's heartbeat consumer
// entry (0x1016) that the master changed, read before it wrote, while its own
// heartbeat still runs, and leaves the drives pre-operational; a drive then
// raises no heartbeat event when the master goes quiet.
#include <gtest/gtest.h>

#include <memory>

#include "lindelta/canopen/sdo_abort.hpp"
#include "rig.hpp"

using namespace lindelta;
using namespace lindelta::canopen;
using namespace std::chrono_literals;
using lindelta::test::Rig;
using lindelta::test::rig_config;

namespace {

std::uint32_t consumer(Rig& rig, int i) {
  std::uint32_t v = 0xFFFFFFFF;
  EXPECT_EQ(rig.drive(i).read(0x1016, 1, v), 0u);
  return v;
}

// Time passes with nobody on the bus but the drives (the master's process is gone).
void silence(Rig& rig, can::Nanos t) {
  for (can::Nanos k{0}; k < t; k += 1ms) {
    rig.hub.advance(1ms);
    rig.pump();
    for (auto& d : rig.drives) d->step_motor(1e-3);
  }
}

// Seeds 0x1016:01 of drive `i` with `v` once it has booted (as a drive's stored configuration would).
void seed_consumer(Rig& rig, int i, std::uint32_t v) {
  auto done = std::make_shared<bool>(false);
  rig.hub.set_idle([&rig, i, v, done] {
    rig.pump();
    if (!*done && rig.drive(i).nmt_state() != NmtState::Unknown) {
      rig.drive(i).write(0x1016, 1, v);
      *done = true;
    }
  });
}

}  // namespace

TEST(LeavingTheBus, ConsumerEntriesPutBackAndNoHeartbeatEventAfterANormalEnd) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  for (int i = 0; i < 3; ++i) EXPECT_EQ(consumer(rig, i), 127u << 16 | 150u);
  ASSERT_GE(rig.enable_all(), 0);
  for (int k = 0; k < 300; ++k) rig.cycle();
  for (int i = 0; i < 3; ++i) rig.proxy(i).request_disable_voltage();
  for (int k = 0; k < 5; ++k) rig.cycle();
  std::uint32_t emcys = 0;
  for (auto& d : rig.drives) emcys += d->emcy_sent();
  const ReleaseResult r = rig.master->release();
  EXPECT_TRUE(r.ok());
  EXPECT_FALSE(rig.master->running());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(consumer(rig, i), 0u);  // what the drive had after its reset
    EXPECT_EQ(rig.drive(i).nmt_state(), NmtState::PreOperational);
    EXPECT_EQ(rig.drive(i).state(), Cia402State::SwitchOnDisabled);
  }
  silence(rig, 2s);  // far beyond the 150 ms consumer time
  std::uint32_t after = 0;
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(rig.drive(i).state(), Cia402State::SwitchOnDisabled);
    after += rig.drive(i).emcy_sent();
  }
  EXPECT_EQ(after, emcys);  // no EMCY 0x8130
  EXPECT_TRUE(rig.master->release().ok());  // idempotent: nothing left to do
}

TEST(LeavingTheBus, HeartbeatKeepsRunningUntilEveryEntryIsBack) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  for (int k = 0; k < 100; ++k) rig.cycle();
  for (int i = 0; i < 3; ++i) rig.drive(i).set_sdo_delay(120ms);  // the restore takes 360 ms
  rig.drain_sniffer();
  const can::Nanos t0 = rig.hub.now();
  EXPECT_TRUE(rig.master->release().ok());
  EXPECT_GE(rig.hub.now() - t0, 360ms);
  int heartbeats = 0;
  can::Frame f;
  while (rig.sniffer.poll(f) == can::RecvStatus::Ok) heartbeats += f.id == 0x77F;
  EXPECT_GE(heartbeats, 6);  // every 50 ms while it waited
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(consumer(rig, i), 0u);
    EXPECT_NE(rig.drive(i).state(), Cia402State::Fault);
  }
  silence(rig, 1s);
  for (int i = 0; i < 3; ++i) EXPECT_NE(rig.drive(i).state(), Cia402State::Fault);
}

TEST(LeavingTheBus, ReadBeforeWriteRestoresWhatTheDriveHad) {
  Rig rig(rig_config(DriveMode::Csp));
  seed_consumer(rig, 0, 5u << 16 | 500u);    // watching another node: overwritten, then put back
  rig.master->configure();
  rig.hub.set_idle([&] { rig.pump(); });
  rig.master->start();
  EXPECT_EQ(consumer(rig, 0), 127u << 16 | 150u);
  EXPECT_TRUE(rig.master->release().ok());
  EXPECT_EQ(consumer(rig, 0), 5u << 16 | 500u);
  EXPECT_EQ(consumer(rig, 1), 0u);
}

TEST(LeavingTheBus, AnEntryThatAlreadyWatchesTheMasterIsReused) {
  Rig rig(rig_config(DriveMode::Csp));
  seed_consumer(rig, 1, 127u << 16 | 400u);  // the master's node, another time: adjusted, then put back
  rig.master->configure();
  rig.hub.set_idle([&] { rig.pump(); });
  rig.master->start();
  EXPECT_EQ(consumer(rig, 1), 127u << 16 | 150u);
  EXPECT_TRUE(rig.master->release().ok());
  EXPECT_EQ(consumer(rig, 1), 127u << 16 | 400u);
}

TEST(LeavingTheBus, TheDestructorReleasesIfNobodyDid) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  for (int k = 0; k < 10; ++k) rig.cycle();
  rig.master.reset();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(consumer(rig, i), 0u);
    EXPECT_EQ(rig.drive(i).nmt_state(), NmtState::PreOperational);
  }
}

TEST(LeavingTheBus, ADriveThatDoesNotAnswerIsReportedTheOthersAreRestored) {
  Rig rig(rig_config(DriveMode::Csp));
  rig.bring_up();
  rig.drive(1).set_silent(true);
  const ReleaseResult r = rig.master->release();
  ASSERT_EQ(r.restore_failed.size(), 1u);
  EXPECT_EQ(r.restore_failed[0].node(), 2);
  EXPECT_EQ(r.restore_failed[0].index(), 0x1016);
  EXPECT_EQ(r.restore_failed[0].subindex(), 1);
  EXPECT_EQ(r.restore_failed[0].failure(), SdoFailure::Timeout);
  EXPECT_TRUE(r.nmt_failed.empty());
  EXPECT_EQ(consumer(rig, 0), 0u);
  EXPECT_EQ(consumer(rig, 2), 0u);
}
