// What the cell thread makes of the cycle's output: notifications, the event
// log, the status object, the waiting replies.
#include <fmt/format.h>

#include <cstdint>
#include <iterator>

#include "cell_impl.hpp"
#include "lindelta/canopen/cia402.hpp"
#include "lindelta/io/json_escape.hpp"

namespace lindelta::cell {

namespace {
const char* mode_of(const Snapshot& s) {
  if (s.jogging) return "\"jog\"";
  return s.job ? "\"auto\"" : "null";
}
constexpr const char* kModes[] = {"null", "\"auto\"", "\"jog\""};  // CellEvent::mode
}  // namespace

void Cell::Impl::log_event(const std::string& json) { record->event(json); }

void Cell::Impl::on_event(const CellEvent& e) {
  std::string j;
  switch (e.kind) {
    case EventKind::State:
      j = fmt::format(R"({{"state":"{}","previous":"{}","mode":{},"cause":"{}","t":{}}})", to_string(e.state),
                      to_string(e.previous), kModes[e.mode < 3 ? e.mode : 0], io::json_escape(e.cause), num(e.t));
      if (e.state == GroupState::Standby || e.state == GroupState::Disabled || e.state == GroupState::ErrorStop)
        stopping = false;
      server->publish("state", j);
      log_event(fmt::format(R"({{"t":{},"event":"state","state":"{}","previous":"{}","cause":"{}"}})", num(e.t),
                            to_string(e.state), to_string(e.previous), io::json_escape(e.cause)));
      break;
    case EventKind::Started:
      log_event(fmt::format(R"({{"t":{},"event":"started","id":{},"kind":"{}"}})", num(e.t), e.job, to_string(e.job_kind)));
      break;
    case EventKind::Done: {
      const double error = e.at.allFinite() ? (e.at - e.target).norm() : std::nan("");
      j = fmt::format(R"({{"id":{},"kind":"{}","outcome":"{}","target":{},"at":{},"error":{},"t_start":{},"t_end":{}}})",
                      e.job, to_string(e.job_kind), to_string(e.outcome), vec_json(e.target), vec_json(e.at), num(error),
                      e.t_start >= 0 ? num(e.t_start) : "null", e.t_start >= 0 ? num(e.t) : "null");
      if (outstanding > 0) --outstanding;
      server->publish("done", j);
      log_event(fmt::format(R"({{"t":{},"event":"done",{})", num(e.t), j.substr(1)));
      break;
    }
    case EventKind::Fault:
      j = fmt::format(R"({{"node":{},"code":{},"text":"{}","cause":"{}","state":"{}","t":{}}})", e.node, e.code,
                      io::json_escape(e.text), io::json_escape(e.cause), to_string(e.state), num(e.t));
      last_fault = j;
      server->publish("fault", j);
      log_event(fmt::format(R"({{"t":{},"event":"fault",{})", num(e.t), j.substr(1)));
      break;
    case EventKind::Grasp: break;
  }
}

void Cell::Impl::on_snapshot(const Snapshot& s) {
  snap = s;
  have_snap = true;
  if (s.state == GroupState::Standby || s.state == GroupState::Moving) latency.add(s.latency_ns);
  // At most 1 kHz of wall time: every cycle when paced, a sample of them unpaced.
  if (!opt.pace && s.t - last_motion_t < 0.0009) return;
  last_motion_t = s.t;
  server->publish("motion", motion_json(s));
  ++motion_published;
}

std::string Cell::Impl::motion_json(const Snapshot& s) const {
  std::string out = fmt::format(R"({{"cycle":{},"t":{},"state":"{}","override_now":{},"job":{},"platform":{},"ref":{},"drives":[)",
                                s.cycle, num(s.t), to_string(s.state), num(s.override_now),
                                s.job ? std::to_string(s.job) : "null", s.platform_ok ? vec_json(s.platform) : "null",
                                vec_json(s.ref));
  for (std::size_t i = 0; i < 3; ++i) {
    const DriveSnapshot& d = s.drives[i];
    fmt::format_to(std::back_inserter(out), R"({}{{"position":{},"velocity":{},"torque":{},"torque_model":{},"position_ref":{},"following_error":{}}})",
                   i ? "," : "", num(d.position), num(d.velocity), num(d.torque), num(d.torque_model), num(d.position_ref),
                   num(d.position_ref - d.position));
  }
  fmt::format_to(std::back_inserter(out), R"(],"latency_us":{}}})", num(static_cast<double>(s.latency_ns) * 1e-3));
  return out;
}

// The wake-up latency histogram in bins an operator reads (1-2-5 µs steps):
// counts[k] woke in [edges[k], edges[k+1]); the last bin is open-ended.
std::string Cell::Impl::latency_hist_json() const {
  static constexpr int kEdgesUs[] = {0, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000, 20000};
  std::string edges, counts;
  constexpr int n = static_cast<int>(std::size(kEdgesUs));
  for (int k = 0; k < n; ++k) {
    const std::int64_t lo = kEdgesUs[k] * 1000LL, hi = k + 1 < n ? kEdgesUs[k + 1] * 1000LL : INT64_MAX / 2;
    fmt::format_to(std::back_inserter(edges), "{}{}", k ? "," : "", kEdgesUs[k]);
    fmt::format_to(std::back_inserter(counts), "{}{}", k ? "," : "", latency.count_between(lo, hi));
  }
  return fmt::format(R"({{"edges_us":[{}],"counts":[{}]}})", edges, counts);
}

std::string Cell::Impl::status_json() const {
  const Snapshot& s = snap;
  std::string job = "null";
  if (s.job) {
    const bool two = s.job_kind == JobKind::PickPlace;
    job = fmt::format(R"({{"id":{},"kind":"{}","target":{},"part":{},"parts":{},"progress":{}}})", s.job, to_string(s.job_kind),
                      vec_json(s.job_target), two && !s.job_first_part ? 2 : 1, two ? 2 : 1, num(s.job_progress));
  }
  std::string out = fmt::format(
      R"({{"state":"{}","mode":{},"override":{},"override_now":{},"queue":{},"job":{},"platform":{},"payload":{},"drives":[)",
      to_string(state()), mode_of(s), num(override_factor), num(s.override_now), std::max(0, outstanding - (s.job ? 1 : 0)),
      job, s.platform_ok ? fmt::format(R"({{"x":{},"y":{},"z":{}}})", num(s.platform.x()), num(s.platform.y()), num(s.platform.z()))
                         : std::string("null"),
      num(s.payload));
  for (std::size_t i = 0; i < 3; ++i) {
    const DriveSnapshot& d = s.drives[i];
    fmt::format_to(std::back_inserter(out),
                   R"({}{{"node":{},"cia402":"{}","statusword":{},"position":{},"velocity":{},"torque":{},"homed":{},"fault":{}}})",
                   i ? "," : "", d.node, canopen::to_string(static_cast<canopen::Cia402State>(d.cia402)), d.statusword,
                   num(d.position), num(d.velocity), num(d.torque), !d.incremental ? "null" : d.homed ? "true" : "false",
                   d.fault ? "true" : "false");
  }
  fmt::format_to(std::back_inserter(out),
                 R"(],"last_fault":{},"cycle":{},"t":{},"latency_us":{{"p50":{},"p99":{},"max":{},"count":{},"hist":{}}},"holder":{}}})",
                 last_fault, s.cycle, num(s.t), num(latency.quantile_ns(0.5) * 1e-3), num(latency.quantile_ns(0.99) * 1e-3),
                 num(static_cast<double>(latency.max_ns()) * 1e-3), latency.count(), latency_hist_json(),
                 server->control_holder() ? std::to_string(*server->control_holder()) : "null");
  return out;
}

}  // namespace lindelta::cell
