#include "lindelta/run/report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "lindelta/io/json_escape.hpp"
#include "lindelta/io/line_writer.hpp"

namespace lindelta::run {

TorqueComparison compare(const std::vector<CycleRecord>& rows, bool path_only) {
  TorqueStats st(path_only ? Span::Path : Span::Motion);
  for (const CycleRecord& r : rows) st.add(r);
  return st.result();
}

namespace {
std::string table(const char* title, const TorqueComparison& c) {
  std::string s = fmt::format("{} ({} cycles)\n", title, c.samples);
  s += "  motor  rms(meas-model) [N·m]  peak [N·m]  rms(model) [N·m]  correlation  tracking rms/peak [mm]\n";
  for (int i = 0; i < 3; ++i)
    s += fmt::format("  {:>5}  {:>21.5f}  {:>10.5f}  {:>16.5f}  {:>11.5f}  {:>9.4f} / {:.4f}\n", i + 1, c.rms_diff[i],
                     c.peak_diff[i], c.rms_model[i], c.correlation[i], 1e3 * c.rms_tracking[i],
                     1e3 * c.peak_tracking[i]);
  return s;
}

std::string json_cmp(const TorqueComparison& c) {
  const auto arr = [](const std::array<double, 3>& a) { return fmt::format("[{:.9g}, {:.9g}, {:.9g}]", a[0], a[1], a[2]); };
  return fmt::format(
      "{{\"samples\": {}, \"rms_diff_Nm\": {}, \"peak_diff_Nm\": {}, \"rms_model_Nm\": {}, \"correlation\": {}, "
      "\"rms_tracking_m\": {}, \"peak_tracking_m\": {}}}",
      c.samples, arr(c.rms_diff), arr(c.peak_diff), arr(c.rms_model), arr(c.correlation), arr(c.rms_tracking),
      arr(c.peak_tracking));
}

}  // namespace

std::string format_report(const RunReport& r) {
  std::string s = fmt::format("lindelta run: trajectory {}, mode {}, bus {}, {} Hz\noutcome: {}\n", r.trajectory,
                              r.mode, r.bus, r.rate, r.outcome);
  if (!r.realtime.empty()) s += fmt::format("real-time: {}\n", r.realtime);
  if (!r.bus_budget.empty()) s += fmt::format("bus budget: {}\n", r.bus_budget);
  if (!r.bus_log.empty()) s += fmt::format("bus log: {} (candump log format)\n", r.bus_log);
  s += fmt::format("payload: {} kg ({})\n", r.payload_kg, r.payload_source);
  if (!r.sim_engine.empty())
    s += fmt::format("simulated robot: engine {}, loop-closure residual max {:.3g} m, rms {:.3g} m, velocity max {:.3g} m/s\n",
                     r.sim_engine, r.closure_max_m, r.closure_rms_m, r.closure_velocity_max);
  s += format_lifecycle(r.lifecycle);
  s += table("measured vs model torque, path", r.path);
  s += table("measured vs model torque, whole motion (approach, path, stop)", r.motion);
  if (!r.moves.empty()) {
    s += "tracking per move, |d_ref - d| rms / peak [mm], motors 1 2 3:\n";
    for (std::size_t k = 0; k < r.moves.size(); ++k) {
      const TorqueComparison& p = r.moves[k];
      const std::string name = k < r.move_names.size() ? r.move_names[k] : fmt::format("move {}", k + 1);
      if (p.samples == 0) {
        s += fmt::format("  {}: no cycles\n", name);
        continue;
      }
      s += fmt::format("  {}: {:.3f}/{:.3f}  {:.3f}/{:.3f}  {:.3f}/{:.3f}  ({} cycles)\n", name,
                       1e3 * p.rms_tracking[0], 1e3 * p.peak_tracking[0], 1e3 * p.rms_tracking[1],
                       1e3 * p.peak_tracking[1], 1e3 * p.rms_tracking[2], 1e3 * p.peak_tracking[2], p.samples);
    }
  }
  const CycleStats& c = r.cycles;
  s += fmt::format(
      "cycles: {}  wake-up latency p50 {:.1f} us, p99 {:.1f} us, p99.9 {:.1f} us, max {:.1f} us (mean {:.1f})\n"
      "overruns {}  ring drops {}  torque-clamped cycles {}\n"
      "bus: tx buffer full {}, tx errors {}, rx errors {}, error frames {}, unexpected {}, malformed {}\n",
      c.cycles, c.latency_p50_us, c.latency_p99_us, c.latency_p999_us, c.latency_max_us, c.latency_mean_us, c.overruns,
      c.ring_drops, c.torque_clamped, c.bus_tx_full, c.bus_tx_errors, c.bus_rx_errors, c.bus_error_frames,
      c.unexpected_frames, c.malformed_frames);
  s += fmt::format("run.csv: {} rows (--record {}) of {} cycles recorded", r.rows_written, r.record, r.rows_seen);
  if (c.ring_drops) s += fmt::format(", {} rows dropped by a full ring", c.ring_drops);
  if (r.rows_seen + c.ring_drops < c.cycles)
    s += fmt::format(", {} cycles reading positions before enabling (not recorded)", c.cycles - r.rows_seen - c.ring_drops);
  s += "\n";
  return s;
}

std::string report_json(const RunReport& r) {
  const CycleStats& c = r.cycles;
  std::string moves;
  for (std::size_t k = 0; k < r.moves.size(); ++k)
    moves += fmt::format("{}{{\"name\": \"{}\", \"tracking\": {}}}", k ? ", " : "",
                         io::json_escape(k < r.move_names.size() ? r.move_names[k] : std::string()), json_cmp(r.moves[k]));
  return fmt::format(
      "{{\n  \"trajectory\": \"{}\", \"mode\": \"{}\", \"bus\": \"{}\", \"rate_hz\": {},\n"
      "  \"completed\": {}, \"outcome\": \"{}\", \"realtime\": \"{}\", \"bus_budget\": \"{}\", \"bus_log\": \"{}\",\n"
      "  \"payload_kg\": {}, \"payload_source\": \"{}\", \"record\": \"{}\", \"rows_written\": {}, \"rows_seen\": {},\n"
      "  \"sim\": {{\"engine\": \"{}\", \"closure_max_m\": {:.6g}, \"closure_rms_m\": {:.6g}, \"closure_velocity_max_m_s\": {:.6g}}},\n"
      "  \"lifecycle\": {},\n"
      "  \"path\": {},\n  \"motion\": {},\n  \"moves\": [{}],\n"
      "  \"cycles\": {{\"count\": {}, \"latency_p50_us\": {:.3f}, \"latency_p99_us\": {:.3f}, \"latency_max_us\": {:.3f}, "
      "\"latency_p999_us\": {:.3f}, \"latency_mean_us\": {:.3f}, \"overruns\": {}, \"ring_drops\": {}, \"torque_clamped\": {}, \"bus_tx_full\": {}, "
      "\"bus_tx_errors\": {}, \"bus_rx_errors\": {}, \"bus_error_frames\": {}, \"unexpected_frames\": {}, "
      "\"malformed_frames\": {}}}\n}}\n",
      io::json_escape(r.trajectory), io::json_escape(r.mode), io::json_escape(r.bus), r.rate,
      r.completed ? "true" : "false", io::json_escape(r.outcome), io::json_escape(r.realtime),
      io::json_escape(r.bus_budget), io::json_escape(r.bus_log), r.payload_kg, io::json_escape(r.payload_source), io::json_escape(r.record),
      r.rows_written,
      r.rows_seen, io::json_escape(r.sim_engine), r.closure_max_m, r.closure_rms_m, r.closure_velocity_max,
      lifecycle_json(r.lifecycle), json_cmp(r.path), json_cmp(r.motion), moves, c.cycles, c.latency_p50_us,
      c.latency_p99_us, c.latency_max_us, c.latency_p999_us, c.latency_mean_us, c.overruns, c.ring_drops, c.torque_clamped, c.bus_tx_full,
      c.bus_tx_errors, c.bus_rx_errors, c.bus_error_frames, c.unexpected_frames, c.malformed_frames);
}

void write_report_files(const RunReport& r, const std::string& dir) {
  io::write_file(dir + "/report.txt", format_report(r));
  io::write_file(dir + "/report.json", report_json(r));
}

}  // namespace lindelta::run
