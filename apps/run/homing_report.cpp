#include "homing_report.hpp"

#include <fmt/format.h>

namespace lindelta::run {

HomingReport make_homing_report(const controller::HomingRecord& rec, can::Nanos t0) {
  HomingReport h;
  h.requested = rec.requested;
  h.completed = rec.completed;
  if (!rec.requested) return h;
  for (int k = 0; k < rec.count; ++k) {
    const controller::HomingEvent& e = rec.events[static_cast<std::size_t>(k)];
    h.steps.push_back({controller::to_string(e.kind), e.node, e.cycle, (e.at - t0).count() * 1e-9});
  }
  for (const controller::AxisReference& a : rec.axes)
    h.axes.push_back({a.node, canopen::to_string(a.encoder), a.homed, a.method, a.before, a.after, a.d_before, a.d_after});
  h.platform = {rec.platform.x(), rec.platform.y(), rec.platform.z()};
  return h;
}

std::string format_homing(const HomingReport& h) {
  if (!h.requested) return "";
  std::string s = fmt::format("  homing: {}\n", h.completed ? "completed, the platform position checked" : "not completed");
  for (const HomingStepReport& e : h.steps)
    s += fmt::format("    cycle {:>6}  {:8.3f} s  {}{}\n", e.cycle, e.t, e.step,
                     e.node ? fmt::format(" (node {})", e.node) : std::string());
  s += "    node  encoder      method  referenced before / after  d before / after [m]\n";
  for (const AxisReferenceReport& a : h.axes)
    s += fmt::format("    {:>4}  {:<11}  {:>6}  {:>3} / {:<3}                  {:.6f} / {:.6f}\n", a.node, a.encoder,
                     a.homed ? std::to_string(a.method) : "-", a.before ? "yes" : "no", a.after ? "yes" : "no",
                     a.d_before, a.d_after);
  if (h.completed)
    s += fmt::format("    platform after homing ({:.4f}, {:.4f}, {:.4f}) m\n", h.platform[0], h.platform[1], h.platform[2]);
  return s;
}

std::string homing_json(const HomingReport& h) {
  std::string steps, axes;
  for (const HomingStepReport& e : h.steps)
    steps += fmt::format("{}{{\"step\": \"{}\", \"node\": {}, \"cycle\": {}, \"t_s\": {:.6f}}}", steps.empty() ? "" : ", ",
                         e.step, e.node, e.cycle, e.t);
  for (const AxisReferenceReport& a : h.axes)
    axes += fmt::format(
        "{}{{\"node\": {}, \"encoder\": \"{}\", \"homed\": {}, \"method\": {}, \"referenced_before\": {}, "
        "\"referenced_after\": {}, \"d_before_m\": {:.9g}, \"d_after_m\": {:.9g}}}",
        axes.empty() ? "" : ", ", a.node, a.encoder, a.homed, a.method, a.before, a.after, a.d_before, a.d_after);
  return fmt::format("{{\"requested\": {}, \"completed\": {}, \"steps\": [{}], \"axes\": [{}], \"platform_m\": [{:.9g}, {:.9g}, {:.9g}]}}",
                     h.requested, h.completed, steps, axes, h.platform[0], h.platform[1], h.platform[2]);
}

}  // namespace lindelta::run
