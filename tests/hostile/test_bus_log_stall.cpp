// The cycle never waits on the bus log's file: a writer stuck in write(2) (a
// FIFO whose reader stopped reading, standing in for a file system that
// hangs) counts as stalled after BusLogFile::kStall, backlog() then holds up
// no unpaced run, and finish() gives up after kFinishDeadline saying the log
// is incomplete. (A FIFO as --bus-log is refused by lindelta_ctrl outright:
// test_run_outputs.cpp; here it is handed over as an open descriptor.)
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <thread>

#include "cli.hpp"
#include "lindelta/can/inproc_bus.hpp"
#include "lindelta/io/write_error.hpp"
#include "lindelta/run/bus_log_file.hpp"

using lindelta::run::BusLogFile;
using namespace std::chrono;

namespace {

TEST(BusLogStall, AStuckWriterHoldsUpNobodyAndFinishHasADeadline) {
  std::signal(SIGPIPE, SIG_IGN);  // as lindelta_ctrl does: the stuck write ends in EPIPE, not in death
  lindelta::test::TestDir d("buslog_stall");
  const std::string fifo = lindelta::test::make_fifo(d / "stuck.fifo");
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);  // opens the FIFO, never reads it
  ASSERT_GE(reader, 0);
  const int writer = ::open(fifo.c_str(), O_WRONLY);
  ASSERT_GE(writer, 0);
  lindelta::can::InProcBus hub;
  auto& a = hub.endpoint("a");
  hub.endpoint("b");
  BusLogFile log(a, writer, fifo, "can0", false, 1u << 14);
  // ~40 bytes a line: 20000 frames are far more than the pipe (64 KiB) and stdio's buffer hold.
  for (int i = 0; i < 20000; ++i) {
    log.bus().send(lindelta::can::make_frame(0x181, 8));
    if (i % 1000 == 999) std::this_thread::sleep_for(milliseconds(30));  // the writer takes its share, then sticks
  }
  const auto t0 = steady_clock::now();
  while (!log.stalled() && steady_clock::now() - t0 < seconds(5)) std::this_thread::sleep_for(milliseconds(10));
  ASSERT_TRUE(log.stalled()) << "the writer never got stuck: is the pipe larger than 64 KiB here?";
  EXPECT_EQ(log.backlog(), 0u) << "a stalled writer would hold up an unpaced run";
  const auto f0 = steady_clock::now();
  log.finish();
  const double took = duration<double>(steady_clock::now() - f0).count();
  EXPECT_GE(took, duration<double>(BusLogFile::kFinishDeadline).count() - 0.1);
  EXPECT_LT(took, duration<double>(BusLogFile::kFinishDeadline).count() + 2.0) << "finish() waited on the file";
  EXPECT_TRUE(log.failed());
  EXPECT_EQ(log.error(), fifo + ": took no data for 5 s (a file system that hangs?): the log is incomplete");
  EXPECT_GT(log.dropped(), 0u) << "the full ring drops and counts instead of waiting";
  ::close(reader);  // the stuck write fails (EPIPE), the detached writer closes its file and ends
  std::this_thread::sleep_for(milliseconds(100));
}

TEST(BusLogStall, AFifoPathIsRefusedWhenOpenedEvenWithAReader) {
  lindelta::test::TestDir d("buslog_fifo");
  const std::string fifo = lindelta::test::make_fifo(d / "log.fifo");
  lindelta::can::InProcBus hub;
  auto& a = hub.endpoint("a");
  try {
    BusLogFile log(a, fifo, "can0", false);  // nobody reads: must not block in open
    FAIL() << "a FIFO was opened as a bus log";
  } catch (const lindelta::io::WriteError& e) {
    EXPECT_EQ(std::string(e.what()), fifo + ": is a FIFO (named pipe), not a regular file (writing to it could wait "
                                            "forever for a reader)");
  }
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  EXPECT_THROW(BusLogFile(a, fifo, "can0", false), lindelta::io::WriteError);
  ::close(reader);
}

}  // namespace
