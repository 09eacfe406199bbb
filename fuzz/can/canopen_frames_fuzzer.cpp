// Input: a mode byte, then frames of 11 bytes (id lo, id hi + flags, length, 8 data
// bytes). Every frame goes to the frame decoders, an SDO client mid-transfer,
// the master's receive path and a simulated drive; the raw input is also parsed
// as a candump line. Nothing may crash, hang or trip a sanitizer, and the SDO
// client must always end in a consistent state.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "lindelta/can/bus_log.hpp"
#include "lindelta/can/error_frame.hpp"
#include "lindelta/can/inproc_bus.hpp"
#include "lindelta/canopen/emcy.hpp"
#include "lindelta/canopen/master.hpp"
#include "lindelta/canopen/sdo_client.hpp"
#include "lindelta/sim/drive.hpp"

using namespace lindelta;
using namespace lindelta::canopen;

namespace {

MasterConfig config(DriveMode mode) {
  MasterConfig c;
  c.mode = mode;
  c.bus.heartbeat_period = 0;  // start() then needs no heartbeat
  for (int i = 0; i < 3; ++i) {
    AxisConfig a;
    a.node_id = i + 1;
    a.counts_per_rev = 131072;
    a.rated_torque = 1.27;
    a.max_torque = 3;
    a.pulley_radius = 0.02;
    c.axes.push_back(a);
  }
  return c;
}

void check_at(bool ok, int line) {
  if (ok) return;
  std::fprintf(stderr, "canopen_frames_fuzzer: check failed at line %d\n", line);
  std::abort();
}
#define check(x) check_at((x), __LINE__)

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  {  // candump parser on the raw bytes
    std::string line(reinterpret_cast<const char*>(data), size);
    can::Frame f;
    if (can::parse_candump(line.c_str(), f)) {
      char buf[128];
      check(can::format_candump(f, f.timestamp, "x", buf, sizeof buf) > 0);
      can::Frame g;
      check(can::parse_candump(buf, g) && g.id == f.id && g.len == f.len && g.error == f.error);
    }
  }
  const std::uint8_t mode = data[0];
  can::InProcBus hub(64);
  auto& mep = hub.endpoint("master");
  auto& dep = hub.endpoint("drive");
  Master master(mep, config(mode & 1 ? DriveMode::Cst : DriveMode::Csp));
  master.start();
  sim::DriveParams dp;
  dp.node = 1;
  sim::SimDrive drive(dep, dp);
  drive.power_on(hub.now());
  drive.tick(hub.now() + std::chrono::milliseconds(30));
  for (int i = 0; i < 3; ++i) master.drive(i).request_enable();

  SdoClient sdo(1);
  const can::Nanos timeout = std::chrono::milliseconds(500);
  std::uint8_t payload[40];
  for (int i = 0; i < 40; ++i) payload[i] = static_cast<std::uint8_t>(i * 7);
  switch ((mode >> 1) & 3) {
    case 0: sdo.start_upload(0x1008, 0, hub.now(), timeout); break;
    case 1: sdo.start_download(0x2000, 0, {payload, 2u + (mode >> 3)}, hub.now(), timeout); break;
    case 2: sdo.start_upload(0x6041, 0, hub.now(), timeout); break;
    default: sdo.start_download(0x6040, 0, {payload, 2}, hub.now(), timeout); break;
  }

  for (std::size_t pos = 1; pos + 11 <= size; pos += 11) {
    const std::uint8_t* p = data + pos;
    can::Frame f;
    const std::uint16_t w = static_cast<std::uint16_t>(p[0] | p[1] << 8);
    f.id = w & 0x7FF;
    f.rtr = w & 0x0800;
    f.extended = (w & 0x3000) == 0x3000;
    f.error = (w & 0xC000) == 0xC000;
    if (f.error) f.id = static_cast<std::uint32_t>(p[0]) << 1 | (p[1] & 1);
    f.len = p[2] % 9;
    std::memcpy(f.data.data(), p + 3, 8);
    hub.advance(std::chrono::microseconds(100 * (p[2] >> 4)));

    (void)can::decode_error(f);
    (void)can::describe(can::decode_error(f));
    Emcy e;
    if (decode_emcy(f, e)) (void)describe_emcy(e.code);
    (void)classify(f.id);

    // The SDO client sees everything as if it came from its server.
    can::Frame s = f;
    if (p[2] & 0x80) s.id = 0x581;
    sdo.on_frame(s, hub.now());
    sdo.on_time(hub.now());
    if (sdo.has_request()) {
      check(sdo.request().id == 0x601 && sdo.request().len == 8);
      sdo.request_sent();
    }
    check(sdo.data().size() <= SdoClient::capacity);
    if (sdo.state() == SdoState::Aborted || sdo.state() == SdoState::TimedOut) check(sdo.abort_code() != 0);

    mep.deliver(f);
    drive.handle(s, hub.now());
    drive.tick(hub.now());
    drive.step_motor(1e-3);
    if (pos % 3 == 1) {
      master.read(hub.now());
      for (int i = 0; i < 3; ++i) {
        const DriveProxy& d = master.drive(i);
        check(d.reason() != nullptr && std::strlen(d.reason()) < 160);
        if (!d.healthy()) check(d.reason()[0] != '\0' || master.stats().bus_off);
      }
      master.write(hub.now());
    }
  }
  return 0;
}
