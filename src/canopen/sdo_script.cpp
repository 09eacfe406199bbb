#include "lindelta/canopen/sdo_script.hpp"

#include "lindelta/canopen/pdo.hpp"
#include "lindelta/canopen/sdo_abort.hpp"
#include "seconds.hpp"

namespace lindelta::canopen {

using namespace std::chrono_literals;

namespace {
// Between two reads of an Await: the drive is given time, the bus is spared.
constexpr can::Nanos kAwaitPoll = 10ms;
}  // namespace

const char* to_string(SdoScriptFailure f) noexcept {
  switch (f) {
    case SdoScriptFailure::None: return "none";
    case SdoScriptFailure::Aborted: return "aborted by the drive";
    case SdoScriptFailure::Timeout: return "no SDO answer in time";
    case SdoScriptFailure::Mismatch: return "reads back another value";
    case SdoScriptFailure::NotShown: return "value not shown in time";
    case SdoScriptFailure::Cancelled: return "cancelled";
  }
  return "?";
}

void SdoScript::clear() noexcept {
  count_ = next_ = 0;
  reading_back_ = in_flight_ = await_started_ = false;
  state_ = SdoScriptState::Idle;
  failure_ = SdoScriptFailure::None;
  abort_ = got_ = 0;
  values_.fill(0);
}

bool SdoScript::add(const SdoStep& step) noexcept {
  if (count_ >= capacity || running()) return false;
  steps_[static_cast<std::size_t>(count_++)] = step;
  return true;
}

void SdoScript::start() noexcept {
  next_ = 0;
  reading_back_ = in_flight_ = await_started_ = false;
  failure_ = SdoScriptFailure::None;
  abort_ = got_ = 0;
  retry_at_ = can::Nanos{0};
  state_ = count_ > 0 ? SdoScriptState::Running : SdoScriptState::Done;
}

void SdoScript::cancel() noexcept {
  if (state_ != SdoScriptState::Running) return;
  in_flight_ = false;
  fail(SdoScriptFailure::Cancelled);
}

void SdoScript::fail(SdoScriptFailure f, std::uint32_t abort, std::uint32_t got) noexcept {
  state_ = SdoScriptState::Failed;
  failure_ = f;
  abort_ = abort;
  got_ = got;
}

void SdoScript::step_done() noexcept {
  reading_back_ = await_started_ = false;
  if (++next_ >= count_) state_ = SdoScriptState::Done;
}

bool SdoScript::wants_bus(can::Nanos now) const noexcept {
  return state_ == SdoScriptState::Running && !in_flight_ && now >= retry_at_;
}

bool SdoScript::request(SdoClient& client, can::Nanos now, can::Nanos timeout) noexcept {
  if (!wants_bus(now)) return false;
  const SdoStep& s = steps_[static_cast<std::size_t>(next_)];
  if (s.kind == SdoStep::Kind::Await && !await_started_) {
    await_started_ = true;
    await_deadline_ = now + detail::seconds(s.patience);
  }
  const bool upload = s.kind == SdoStep::Kind::Await || s.kind == SdoStep::Kind::Read || reading_back_;
  bool ok;
  if (upload) {
    ok = client.start_upload(s.index, s.sub, now, timeout);
  } else {
    std::uint8_t b[4];
    put_le(b, s.value, s.bytes);
    ok = client.start_download(s.index, s.sub, {b, s.bytes}, now, timeout);
  }
  in_flight_ = ok;
  return ok;
}

void SdoScript::on_result(const SdoClient& c, can::Nanos now) noexcept {
  if (!in_flight_ || state_ != SdoScriptState::Running) return;
  in_flight_ = false;
  const SdoStep& s = steps_[static_cast<std::size_t>(next_)];
  if (c.state() == SdoState::TimedOut) return fail(SdoScriptFailure::Timeout, abort_code::timeout);
  if (c.state() == SdoState::Aborted) return fail(SdoScriptFailure::Aborted, c.abort_code());
  if (c.state() != SdoState::Done) return fail(SdoScriptFailure::Timeout);
  const bool uploaded = s.kind == SdoStep::Kind::Await || s.kind == SdoStep::Kind::Read || reading_back_;
  if (!uploaded) {
    if (s.kind == SdoStep::Kind::Verify) {
      reading_back_ = true;  // the same object, read back next
      return;
    }
    return step_done();
  }
  const auto data = c.data();
  std::uint32_t v = data.empty() || data.size() > 4 ? 0 : get_le(data.data(), static_cast<int>(data.size()));
  const std::uint32_t mask = s.bytes >= 4 ? 0xFFFFFFFFu : (1u << (8 * s.bytes)) - 1u;
  v &= mask;
  values_[static_cast<std::size_t>(next_)] = v;
  switch (s.kind) {
    case SdoStep::Kind::Verify:
      if (v != (s.value & mask)) return fail(SdoScriptFailure::Mismatch, 0, v);
      return step_done();
    case SdoStep::Kind::Await:
      if (v == (s.value & mask)) return step_done();
      got_ = v;
      if (now >= await_deadline_) return fail(SdoScriptFailure::NotShown, 0, v);
      retry_at_ = now + kAwaitPoll;
      return;
    default:
      return step_done();
  }
}

}  // namespace lindelta::canopen
