// The master's blocking primitives (set-up only): SDO transfers that keep
// handling every other frame while they wait, NMT commands retried on a full
// transmit buffer, and waits on a condition. None throws for what the bus or a
// drive does: the outcome says it, and the caller chooses the typed error.
#include <fmt/format.h>

#include <stdexcept>
#include <utility>

#include "lindelta/canopen/master.hpp"
#include "lindelta/canopen/pdo.hpp"
#include "lindelta/canopen/sdo_abort.hpp"
#include "seconds.hpp"

namespace lindelta::canopen {

using namespace std::chrono_literals;

Master::Wait Master::receive_one(can::Nanos timeout) {
  if (cancelled()) return Wait::Cancelled;
  if (heartbeat_on_) produce_heartbeat(bus_.now());
  can::Frame f;
  const can::RecvStatus r = bus_.receive(f, timeout);
  if (r == can::RecvStatus::Ok) dispatch(f, bus_.now());
  return r == can::RecvStatus::Error ? Wait::BusFailed : Wait::Done;
}

Master::Wait Master::wait_until(can::Nanos deadline, bool (Master::*done)() const) {
  while (!(this->*done)()) {
    const can::Nanos now = bus_.now();
    if (now >= deadline) return cancelled() ? Wait::Cancelled : Wait::Timeout;
    const Wait w = receive_one(std::min<can::Nanos>(10ms, deadline - now));
    if (w != Wait::Done) return w;
  }
  return Wait::Done;
}

Master::Wait Master::send_nmt(NmtCommand c, int node) {
  const can::Frame f =
      can::make_frame(cob::nmt, 2, {static_cast<std::uint8_t>(c), static_cast<std::uint8_t>(node)});
  const can::Nanos deadline = bus_.now() + detail::seconds(cfg_.bus.sdo_timeout);
  for (;;) {
    if (cancelled()) return Wait::Cancelled;
    const can::SendStatus s = bus_.send(f);
    if (s == can::SendStatus::Ok) return Wait::Done;
    if (s == can::SendStatus::Error || bus_.now() > deadline) return Wait::BusFailed;
    const Wait w = receive_one(1ms);  // ENOBUFS: let the queue drain while handling what comes in
    if (w != Wait::Done) return w;
  }
}

void Master::throw_cancelled(int node, std::uint16_t index, std::uint8_t sub) const {
  throw BringUpError(BringUpFailure::Cancelled, node, index, sub, 0,
                     node ? fmt::format("node {}: cancelled during bring-up", node) : "CANopen: cancelled during bring-up");
}

void Master::check(Wait w, const char* what) const {
  if (w == Wait::Cancelled) throw_cancelled(0);
  if (w == Wait::BusFailed)
    throw BringUpError(BringUpFailure::BusFailure, 0, 0, 0, 0,
                       fmt::format("CANopen {}: {}: the bus refused the frame or failed", bus_.name(), what));
}

Master::Transfer Master::transfer(int node, SdoDirection dir, std::uint16_t index, std::uint8_t sub,
                                  std::span<const std::uint8_t> data) {
  // Whatever is queued now came before this request: a late answer to an aborted
  // one must not pass for the answer to this one (dispatch drops it while idle).
  can::Frame f;
  for (int i = 0; i < 4096 && bus_.poll(f) == can::RecvStatus::Ok; ++i) dispatch(f, bus_.now());
  sdo_.set_node(static_cast<std::uint8_t>(node));
  const can::Nanos timeout = detail::seconds(cfg_.bus.sdo_timeout);
  const bool started = dir == SdoDirection::Upload ? sdo_.start_upload(index, sub, bus_.now(), timeout)
                                                   : sdo_.start_download(index, sub, data, bus_.now(), timeout);
  if (!started)  // the caller's mistake, not the drive's
    throw std::invalid_argument(fmt::format("node {}: SDO 0x{:04X}:{:02X}: {} bytes (1..{} allowed)", node, index, sub,
                                            data.size(), SdoClient::capacity));
  bool buffer_full = false;
  if (cancelled()) {
    sdo_.abort(abort_code::general);
    sdo_.request_sent();  // nothing was sent yet
    return {Transfer::End::Cancelled, SdoFailure::AbortedByDrive, 0};
  }
  while (sdo_.state() == SdoState::Busy || sdo_.has_request()) {
    if (sdo_.has_request()) {
      const can::SendStatus s = bus_.send(sdo_.request());
      buffer_full = s == can::SendStatus::BufferFull;  // retried; the SDO timeout still runs
      if (s == can::SendStatus::Ok) sdo_.request_sent();
      if (s == can::SendStatus::Error) {
        sdo_.abort(abort_code::general);
        sdo_.request_sent();
        return {Transfer::End::Failed, SdoFailure::SendFailed, 0};
      }
    }
    if (sdo_.state() != SdoState::Busy) break;
    const Wait w = receive_one(1ms);
    if (w != Wait::Done) {
      sdo_.abort(abort_code::general);  // the drive is told (if the bus still takes a frame)
      if (sdo_.has_request()) (void)bus_.send(sdo_.request());
      sdo_.request_sent();
      if (w == Wait::Cancelled) return {Transfer::End::Cancelled, SdoFailure::AbortedByDrive, 0};
      return {Transfer::End::Failed, SdoFailure::ReceiveFailed, 0};
    }
    sdo_.on_time(bus_.now());
    if (guard_node_ == node && find(node)->boots_ != guard_boots_) {
      sdo_.abort(abort_code::general);
      sdo_.request_sent();  // the rebooted node has no transfer to abort
      return {Transfer::End::Rebooted, SdoFailure::AbortedByDrive, 0};
    }
  }
  switch (sdo_.state()) {
    case SdoState::TimedOut:
      return {Transfer::End::Failed, buffer_full ? SdoFailure::SendFailed : SdoFailure::Timeout,
              buffer_full ? 0 : abort_code::timeout};
    case SdoState::Aborted:
      return {Transfer::End::Failed, sdo_.aborted_by_server() ? SdoFailure::AbortedByDrive : SdoFailure::BadAnswer,
              sdo_.abort_code()};
    default:
      return {};
  }
}

SdoError Master::sdo_error(int node, SdoDirection dir, std::uint16_t index, std::uint8_t sub, const Transfer& t,
                           std::span<const std::uint8_t> data) const {
  std::string what = fmt::format("SDO {} 0x{:04X}:{:02X} ({})", dir == SdoDirection::Upload ? "upload" : "download",
                                 index, sub, object_name(index));
  if (dir == SdoDirection::Download && !data.empty() && data.size() <= 4) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < data.size(); ++i) v |= std::uint32_t(data[i]) << (8 * i);
    what += fmt::format(" = 0x{:X}", v);
  }
  std::string text;
  switch (t.failure) {
    case SdoFailure::AbortedByDrive:
      text = fmt::format("aborted by the drive with 0x{:08X} ({})", t.abort_code, describe_abort(t.abort_code));
      break;
    case SdoFailure::BadAnswer:
      text = fmt::format("bad SDO answer, aborted with 0x{:08X} ({})", t.abort_code, describe_abort(t.abort_code));
      break;
    case SdoFailure::Timeout:
      text = fmt::format("no SDO answer within {:.0f} ms", cfg_.bus.sdo_timeout * 1e3);
      break;
    case SdoFailure::BadLength:
      text = fmt::format("{} bytes, expected 1..4", sdo_.data().size());
      break;
    case SdoFailure::SendFailed:
      text = fmt::format("could not send on {} (transmit buffer full for {:.0f} ms, or a send error)", bus_.name(),
                         cfg_.bus.sdo_timeout * 1e3);
      break;
    case SdoFailure::ReceiveFailed:
      text = fmt::format("receive failed on {}", bus_.name());
      break;
  }
  return SdoError(node, index, sub, dir, t.failure, t.abort_code, fmt::format("node {}: {}: {}", node, what, text));
}

// ---------------------------------------------------------------- public helpers

std::vector<std::uint8_t> Master::sdo_upload(int node, std::uint16_t index, std::uint8_t sub) {
  const Transfer t = transfer(node, SdoDirection::Upload, index, sub);
  if (t.end == Transfer::End::Cancelled) throw_cancelled(node, index, sub);
  if (t.end != Transfer::End::Done) throw sdo_error(node, SdoDirection::Upload, index, sub, t);
  auto d = sdo_.data();
  return {d.begin(), d.end()};
}

std::uint32_t Master::sdo_read_u32(int node, std::uint16_t index, std::uint8_t sub) {
  Transfer t = transfer(node, SdoDirection::Upload, index, sub);
  if (t.end == Transfer::End::Cancelled) throw_cancelled(node, index, sub);
  if (t.end == Transfer::End::Done && (sdo_.data().empty() || sdo_.data().size() > 4))
    t = {Transfer::End::Failed, SdoFailure::BadLength, 0};
  if (t.end != Transfer::End::Done) throw sdo_error(node, SdoDirection::Upload, index, sub, t);
  std::uint32_t x = 0;
  for (std::size_t i = 0; i < sdo_.data().size(); ++i) x |= std::uint32_t(sdo_.data()[i]) << (8 * i);
  return x;
}

void Master::sdo_download(int node, std::uint16_t index, std::uint8_t sub, std::span<const std::uint8_t> data) {
  const Transfer t = transfer(node, SdoDirection::Download, index, sub, data);
  if (t.end == Transfer::End::Cancelled) throw_cancelled(node, index, sub);
  if (t.end != Transfer::End::Done) throw sdo_error(node, SdoDirection::Download, index, sub, t, data);
}

std::uint32_t Master::sdo_try_write(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes) {
  std::uint8_t b[4];
  put_le(b, value, bytes);
  const std::span<const std::uint8_t> data{b, static_cast<std::size_t>(bytes)};
  const Transfer t = transfer(node, SdoDirection::Download, index, sub, data);
  if (t.end == Transfer::End::Cancelled) throw_cancelled(node, index, sub);
  if (t.end == Transfer::End::Failed && t.failure == SdoFailure::AbortedByDrive) return t.abort_code;
  if (t.end != Transfer::End::Done) throw sdo_error(node, SdoDirection::Download, index, sub, t, data);
  return 0;
}

void Master::sdo_write(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes) {
  std::uint8_t b[4];
  put_le(b, value, bytes);
  sdo_download(node, index, sub, {b, static_cast<std::size_t>(bytes)});
}

bool Master::refresh_feedback(std::size_t i) {
  DriveProxy& d = drives_.at(i);
  const bool was = std::exchange(uncancellable_, true);  // for the report after a stop: never cancelled
  Transfer t = transfer(d.node_, SdoDirection::Upload, od::statusword, 0);
  if (t.end == Transfer::End::Done && sdo_.data().size() == 2) {
    const std::uint32_t status = get_le(sdo_.data().data(), 2);
    t = transfer(d.node_, SdoDirection::Upload, od::position_actual, 0);
    if (t.end == Transfer::End::Done && sdo_.data().size() == 4) {
      d.fb_.statusword = static_cast<std::uint16_t>(status);
      d.fb_.state = decode_state(d.fb_.statusword);
      d.fb_.position_counts = static_cast<std::int32_t>(get_le(sdo_.data().data(), 4));
      d.fb_.position = d.scale_.to_metres(d.fb_.position_counts);
      uncancellable_ = was;
      return true;
    }
  }
  uncancellable_ = was;
  return false;
}

}  // namespace lindelta::canopen
