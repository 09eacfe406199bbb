#include "lindelta/run/lifecycle_report.hpp"

#include <fmt/format.h>

#include "homing_report.hpp"
#include "lindelta/io/json_escape.hpp"

namespace lindelta::run {

using namespace controller;

namespace {

const char* final_name(FinalState f) { return f == FinalState::Shutdown ? "ready to switch on" : "switch on disabled"; }

}  // namespace

LifecycleReport make_lifecycle_report(const Lifecycle& lc, const std::string& seen_while, can::Nanos t0) {
  LifecycleReport r;
  const Outcome& o = lc.outcome();
  const double T = lc.period();
  r.final_state = to_string(lc.state());
  r.cause = to_string(o.cause);
  r.node = o.node;
  r.seen_while = seen_while;
  r.signal = o.signal ? signal_name(o.signal) : "";
  r.later_signals = o.later_signals;
  r.seen_cycle = o.cycle;
  r.stop_cycle = lc.stop_cycle();
  for (int k = 0; k < lc.transition_count(); ++k) {
    const Transition& tr = lc.transition(k);
    r.transitions.push_back(
        {to_string(tr.from), to_string(tr.to), tr.cycle, static_cast<double>((tr.at - t0).count()) * 1e-9, tr.timed_out});
    if (!tr.timed_out) continue;
    const LifecycleConfig& c = lc.config();
    if (tr.from == LifecycleState::Enabling)
      r.notes.push_back(fmt::format("enabling timed out after {} s", c.enable_timeout));
    else if (tr.from == LifecycleState::Stopping)
      r.notes.push_back(fmt::format("standstill not confirmed within {} s: power taken off at speed, the holding brakes stop the axes",
                                    c.standstill_timeout));
    else if (tr.from == LifecycleState::Disabling)
      r.notes.push_back(fmt::format("not every drive reached {} within {} s", final_name(c.final_state), c.disable_timeout));
    else if (tr.from == LifecycleState::Configured)
      r.notes.push_back(fmt::format("no TPDO from every drive within {} s", c.feedback_timeout));
  }
  for (std::size_t i = 0; i < kAxes; ++i) {
    const DriveStop& d = lc.drives()[i];
    DriveStopReport& s = r.drives[i];
    s.node = d.node;
    s.ever_enabled = d.ever_enabled;
    s.final_state = canopen::to_string(d.final_state);
    s.reachable = d.reachable;
    s.stopped = d.stop_cycle != 0;
    s.standstill = d.standstill();
    s.stop_cycle = d.stop_cycle;
    s.standstill_cycle = d.standstill_cycle;
    s.final_cycle = d.final_cycle;
    if (d.standstill()) s.stop_time = static_cast<double>(d.standstill_cycle - d.stop_cycle) * T;
    if (d.final_cycle && d.standstill()) s.disable_time = static_cast<double>(d.final_cycle - d.standstill_cycle) * T;
    s.stop_speed = d.stop_speed;
    s.peak_speed = d.peak_speed;
    if (!d.reachable) r.notes.push_back(fmt::format("node {}: no TPDO at the end: its state is not known", d.node));
    if (s.stopped && !d.standstill())
      r.notes.push_back(fmt::format("node {}: standstill not confirmed (last state {})", d.node, s.final_state));
    if (d.final_state == canopen::Cia402State::Fault)
      r.notes.push_back(fmt::format("node {}: left in fault (its own fault reaction stopped it)", d.node));
  }
  return r;
}

std::string format_lifecycle(const LifecycleReport& r) {
  std::string s = fmt::format("lifecycle: {}; cause {}{}, seen {}{}\n", r.final_state, r.cause,
                              r.node ? fmt::format(" (node {})", r.node) : "", r.seen_while.empty() ? "" : "while " + r.seen_while,
                              r.signal.empty() ? "" : fmt::format(", signal {}", r.signal));
  if (r.later_signals > 0)
    s += fmt::format("  {} more signal(s) during the stop: noted, not obeyed (the stop ran to its end)\n", r.later_signals);
  s += "  transitions:";
  for (const TransitionReport& t : r.transitions)
    s += fmt::format(" {}→{} (cycle {}, {:.3f} s{})", t.from, t.to, t.cycle, t.t, t.timed_out ? ", TIMED OUT" : "");
  s += "\n";
  if (r.stop_cycle) {
    s += fmt::format("  stop commanded in cycle {} (cause seen in cycle {})\n", r.stop_cycle, r.seen_cycle);
    s += "  node  final state             standstill  stop time [s]  speed at stop / peak [mm/s]\n";
    for (const DriveStopReport& d : r.drives)
      s += fmt::format("  {:>4}  {:<22}  {:<10}  {:>13}  {:.2f} / {:.2f}\n", d.node, d.final_state,
                       d.standstill ? fmt::format("cycle {}", d.standstill_cycle) : "no",
                       d.stop_time >= 0 ? fmt::format("{:.3f}", d.stop_time) : "-", 1e3 * d.stop_speed,
                       1e3 * d.peak_speed);
  } else {
    s += "  no drive was enabled;";
    for (const DriveStopReport& d : r.drives) s += fmt::format(" node {} {}", d.node, d.final_state);
    s += "\n";
  }
  for (const std::string& n : r.notes) s += "  note: " + n + "\n";
  return s + format_homing(r.homing);
}

std::string lifecycle_json(const LifecycleReport& r) {
  std::string tr, dr, notes;
  for (const TransitionReport& t : r.transitions)
    tr += fmt::format("{}{{\"from\": \"{}\", \"to\": \"{}\", \"cycle\": {}, \"t_s\": {:.6f}, \"timed_out\": {}}}",
                      tr.empty() ? "" : ", ", t.from, t.to, t.cycle, t.t, t.timed_out);
  for (const DriveStopReport& d : r.drives)
    dr += fmt::format(
        "{}{{\"node\": {}, \"ever_enabled\": {}, \"final_state\": \"{}\", \"reachable\": {}, \"stopped\": {}, "
        "\"standstill\": {}, \"stop_cycle\": {}, \"standstill_cycle\": {}, \"final_cycle\": {}, \"stop_time_s\": {:.6f}, "
        "\"disable_time_s\": {:.6f}, \"stop_speed_mps\": {:.6g}, \"peak_speed_mps\": {:.6g}}}",
        dr.empty() ? "" : ", ", d.node, d.ever_enabled, d.final_state, d.reachable, d.stopped, d.standstill,
        d.stop_cycle, d.standstill_cycle, d.final_cycle, d.stop_time, d.disable_time, d.stop_speed, d.peak_speed);
  for (const std::string& n : r.notes) notes += fmt::format("{}\"{}\"", notes.empty() ? "" : ", ", io::json_escape(n));
  return fmt::format(
      "{{\"final_state\": \"{}\", \"cause\": \"{}\", \"node\": {}, \"seen_while\": \"{}\", \"signal\": \"{}\", "
      "\"later_signals\": {}, \"seen_cycle\": {}, \"stop_cycle\": {}, \"transitions\": [{}], \"drives\": [{}], "
      "\"notes\": [{}], \"homing\": {}}}",
      r.final_state, io::json_escape(r.cause), r.node, io::json_escape(r.seen_while), r.signal, r.later_signals, r.seen_cycle, r.stop_cycle,
      tr, dr, notes, homing_json(r.homing));
}

}  // namespace lindelta::run
