#include "lindelta/identify/run_log.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <cstring>

#include "lindelta/identify/error.hpp"
#include "lindelta/io/file_kind.hpp"
#include "lindelta/trajectory/paper_trajectory.hpp"

namespace lindelta::identify {
namespace {

namespace fs = std::filesystem;

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> f;
  std::size_t start = 0;
  for (;;) {
    const std::size_t c = line.find(',', start);
    f.push_back(line.substr(start, c == std::string_view::npos ? std::string_view::npos : c - start));
    if (c == std::string_view::npos) break;
    start = c + 1;
  }
  return f;
}

std::string read_file(const std::string& path) {
  if (const std::string why = io::read_problem(path); !why.empty())  // a FIFO would block the read forever
    throw IdentifyError(fmt::format("{}: cannot read the run log: {}", path, why));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IdentifyError(fmt::format("{}: cannot read the run log ({})", path, std::strerror(errno)));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The payload the run carried, from report.json: its "payload_kg" if it has
// one, else the payload of the trajectory it names (the paper's load tests).
// report.json's "payload_kg": a number in [0, 1000] kg (robot.payload's range),
// else an error at its line (not yaml-cpp's "bad conversion", nor a nan fitted as a mass).
double payload_of(const YAML::Node& v, const std::string& file) {
  const int line = v.Mark().is_null() ? 0 : v.Mark().line + 1;
  const std::string at = line > 0 ? fmt::format("{}:{}", file, line) : file;
  if (!v.IsScalar())
    throw IdentifyError(fmt::format("{}: payload_kg: must be a number of kg (got {})", at, v.IsNull() ? "nothing" : "a list or mapping"));
  const std::string& s = v.Scalar();
  double x = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  const bool number = ec == std::errc() && end == s.data() + s.size();
  if (!number || !std::isfinite(x) || x < 0 || x > 1000)
    throw IdentifyError(fmt::format("{}: payload_kg: must be a finite number in [0, 1000] kg (got '{}'){}", at,
                                    s.size() > 40 ? s.substr(0, 40) + "…" : s,
                                    number || s.empty() ? "" : ": not a number"));
  return x;
}

void read_report(const fs::path& dir, RunLog& log) {
  const std::string file = (dir / "report.json").string();
  if (io::file_kind(file) == io::FileKind::Missing) return;
  if (const std::string why = io::read_problem(file); !why.empty())
    throw IdentifyError(fmt::format("{}: cannot read: {}", file, why));
  std::ifstream in(file);
  if (!in) return;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  // JSON is YAML: the config's parser reads it.
  YAML::Node report;
  try {
    report = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw IdentifyError(fmt::format("{}: malformed JSON: {}", file, e.msg));
  }
  if (report.IsMap() && report["trajectory"] && report["trajectory"].IsScalar())
    log.trajectory = report["trajectory"].Scalar();
  if (const auto p = paper_trajectory(log.trajectory)) log.trajectory_payload = p->payload();
  if (report.IsMap() && report["payload_kg"])
    log.payload = payload_of(report["payload_kg"], file);
  else
    log.payload = log.trajectory_payload;
}

}  // namespace

const char* const required_columns[10] = {"cycle", "t", "segment", "d1", "d2", "d3", "tau_meas1", "tau_meas2", "tau_meas3", nullptr};

RunLog parse_run_log(const std::string& text, const std::string& path) {
  RunLog log;
  log.path = path;
  std::size_t pos = 0, line_no = 0;
  const auto next_line = [&](std::string_view& line) {
    if (pos >= text.size()) return false;
    std::size_t e = text.find('\n', pos);
    if (e == std::string::npos) e = text.size();
    line = std::string_view(text).substr(pos, e - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = e + 1;
    ++line_no;
    return true;
  };
  std::string_view line;
  if (!next_line(line) || line.empty()) throw IdentifyError(fmt::format("{}: empty: no header line", path));
  const std::vector<std::string_view> header = split(line);
  int col[9];
  std::vector<std::string> missing;
  for (int k = 0; k < 9; ++k) {
    auto it = std::find(header.begin(), header.end(), required_columns[k]);
    if (k == 2 && it == header.end()) it = std::find(header.begin(), header.end(), "phase");  // logs before 0.2
    col[k] = it == header.end() ? -1 : static_cast<int>(it - header.begin());
    if (col[k] < 0) missing.emplace_back(required_columns[k]);
  }
  if (!missing.empty())
    throw IdentifyError(fmt::format("{}: missing column{} {} (a run.csv of lindelta_ctrl run has them)", path,
                                    missing.size() > 1 ? "s" : "", fmt::join(missing, ", ")));
  while (next_line(line)) {
    if (line.empty()) continue;
    const std::vector<std::string_view> f = split(line);
    if (f.size() != header.size())
      throw IdentifyError(fmt::format("{}:{}: {} fields, the header has {}", path, line_no, f.size(), header.size()));
    const auto number = [&](int k) {
      const std::string_view s = f[static_cast<std::size_t>(col[k])];
      double v = 0;
      const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      if (ec != std::errc() || end != s.data() + s.size())
        throw IdentifyError(fmt::format("{}:{}: {} is not a number ('{}')", path, line_no, required_columns[k], s));
      if (!std::isfinite(v))
        throw IdentifyError(fmt::format("{}:{}: {} is not finite ('{}')", path, line_no, required_columns[k], s));
      return v;
    };
    LogRow r;
    const double cycle = number(0);
    if (cycle < 0 || cycle != std::floor(cycle))
      throw IdentifyError(fmt::format("{}:{}: cycle is not a count ('{}')", path, line_no, f[static_cast<std::size_t>(col[0])]));
    r.cycle = static_cast<std::uint64_t>(cycle);
    r.t = number(1);
    const std::string_view segment = f[static_cast<std::size_t>(col[2])];
    if (segment == "approach" || segment == "path" || segment == "stop")
      r.motion = true;
    else if (segment != "hold" && segment != "halt" && segment != "fault")
      throw IdentifyError(fmt::format("{}:{}: unknown segment '{}'", path, line_no, segment));
    for (int i = 0; i < 3; ++i) {
      r.d[i] = number(3 + i);
      r.tau[i] = number(6 + i);
    }
    // Outside the motion the record's time stands still or restarts (enabling,
    // the hold before the move); in motion it advances.
    if (!log.rows.empty() && !(r.cycle > log.rows.back().cycle &&
                               (!r.motion || !log.rows.back().motion || r.t > log.rows.back().t)))
      throw IdentifyError(fmt::format("{}:{}: cycle and time must increase (cycle {} at t = {} s after cycle {} at {} s)",
                                      path, line_no, r.cycle, r.t, log.rows.back().cycle, log.rows.back().t));
    log.rows.push_back(r);
  }
  // The period: the median time step between consecutive cycles.
  std::vector<double> steps;
  for (std::size_t k = 1; k < log.rows.size(); ++k)
    if (log.rows[k].cycle == log.rows[k - 1].cycle + 1) steps.push_back(log.rows[k].t - log.rows[k - 1].t);
  if (steps.empty()) throw IdentifyError(fmt::format("{}: {} rows: too few to know the cycle period", path, log.rows.size()));
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  log.period = steps[steps.size() / 2];
  return log;
}

RunLog read_run_log(const std::string& dir) {
  fs::path p(dir);
  std::error_code ec;
  const bool is_dir = fs::is_directory(p, ec);
  const fs::path csv = is_dir ? p / "run.csv" : p;
  RunLog log = parse_run_log(read_file(csv.string()), csv.string());
  read_report(is_dir ? p : p.parent_path(), log);
  return log;
}

}  // namespace lindelta::identify
