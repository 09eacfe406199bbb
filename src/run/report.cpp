#include "lindelta/run/report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "lindelta/io/line_writer.hpp"

namespace lindelta::run {

TorqueComparison compare(const std::vector<CycleRecord>& rows, bool path_only) {
  TorqueComparison c;
  std::array<double, 3> sm{}, smm{}, sx{}, sxx{}, sxy{}, sd2{}, st2{};
  int n = 0;
  for (const CycleRecord& r : rows) {
    const bool take = path_only ? r.phase == Phase::Path
                                : (r.phase == Phase::Approach || r.phase == Phase::Path || r.phase == Phase::Stop);
    if (!take) continue;
    ++n;
    for (int i = 0; i < 3; ++i) {
      const double y = r.tau_meas[i], x = r.tau_model[i], e = y - x, te = r.d_ref[i] - r.d[i];
      sd2[i] += e * e;
      c.peak_diff[i] = std::max(c.peak_diff[i], std::abs(e));
      sx[i] += x;
      sxx[i] += x * x;
      sm[i] += y;
      smm[i] += y * y;
      sxy[i] += x * y;
      st2[i] += te * te;
      c.peak_tracking[i] = std::max(c.peak_tracking[i], std::abs(te));
    }
  }
  c.samples = n;
  if (n == 0) return c;
  for (int i = 0; i < 3; ++i) {
    c.rms_diff[i] = std::sqrt(sd2[i] / n);
    c.rms_model[i] = std::sqrt(sxx[i] / n);
    c.rms_tracking[i] = std::sqrt(st2[i] / n);
    const double cov = sxy[i] / n - (sx[i] / n) * (sm[i] / n);
    const double vx = sxx[i] / n - (sx[i] / n) * (sx[i] / n), vy = smm[i] / n - (sm[i] / n) * (sm[i] / n);
    c.correlation[i] = (vx > 0 && vy > 0) ? cov / std::sqrt(vx * vy) : 0.0;
  }
  return c;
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

std::string escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    if (ch == '"' || ch == '\\') o += '\\';
    if (static_cast<unsigned char>(ch) < 0x20) continue;
    o += ch;
  }
  return o;
}
}  // namespace

std::string format_report(const RunReport& r) {
  std::string s = fmt::format("lindelta run: trajectory {}, mode {}, bus {}, {} Hz\noutcome: {}\n", r.trajectory,
                              r.mode, r.bus, r.rate, r.outcome);
  if (!r.realtime.empty()) s += fmt::format("real-time: {}\n", r.realtime);
  if (!r.bus_budget.empty()) s += fmt::format("bus budget: {}\n", r.bus_budget);
  s += table("measured vs model torque, path", r.path);
  s += table("measured vs model torque, whole motion (approach, path, stop)", r.motion);
  const CycleStats& c = r.cycles;
  s += fmt::format(
      "cycles: {}  wake-up latency p50 {:.1f} us, p99 {:.1f} us, max {:.1f} us (mean {:.1f})\n"
      "overruns {}  ring drops {}  torque-clamped cycles {}\n"
      "bus: tx buffer full {}, tx errors {}, rx errors {}, error frames {}, unexpected {}, malformed {}\n",
      c.cycles, c.latency_p50_us, c.latency_p99_us, c.latency_max_us, c.latency_mean_us, c.overruns, c.ring_drops,
      c.torque_clamped, c.bus_tx_full, c.bus_tx_errors, c.bus_rx_errors, c.bus_error_frames, c.unexpected_frames,
      c.malformed_frames);
  return s;
}

std::string report_json(const RunReport& r) {
  const CycleStats& c = r.cycles;
  return fmt::format(
      "{{\n  \"trajectory\": \"{}\", \"mode\": \"{}\", \"bus\": \"{}\", \"rate_hz\": {},\n"
      "  \"completed\": {}, \"outcome\": \"{}\", \"realtime\": \"{}\", \"bus_budget\": \"{}\",\n"
      "  \"path\": {},\n  \"motion\": {},\n"
      "  \"cycles\": {{\"count\": {}, \"latency_p50_us\": {:.3f}, \"latency_p99_us\": {:.3f}, \"latency_max_us\": {:.3f}, "
      "\"latency_mean_us\": {:.3f}, \"overruns\": {}, \"ring_drops\": {}, \"torque_clamped\": {}, \"bus_tx_full\": {}, "
      "\"bus_tx_errors\": {}, \"bus_rx_errors\": {}, \"bus_error_frames\": {}, \"unexpected_frames\": {}, "
      "\"malformed_frames\": {}}}\n}}\n",
      escape(r.trajectory), escape(r.mode), escape(r.bus), r.rate, r.completed ? "true" : "false", escape(r.outcome),
      escape(r.realtime), escape(r.bus_budget), json_cmp(r.path), json_cmp(r.motion), c.cycles, c.latency_p50_us,
      c.latency_p99_us, c.latency_max_us, c.latency_mean_us, c.overruns, c.ring_drops, c.torque_clamped, c.bus_tx_full,
      c.bus_tx_errors, c.bus_rx_errors, c.bus_error_frames, c.unexpected_frames, c.malformed_frames);
}

void write_report_files(const RunReport& r, const std::string& dir) {
  io::write_file(dir + "/report.txt", format_report(r));
  io::write_file(dir + "/report.json", report_json(r));
}

}  // namespace lindelta::run
