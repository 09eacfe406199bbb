#include "lindelta/run/record.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iterator>

#include "lindelta/io/line_writer.hpp"
#include "lindelta/run/torque_stats.hpp"

namespace lindelta::run {

const char* const run_csv_header =
    "cycle,t,segment,x_ref,y_ref,z_ref,d_ref1,d_ref2,d_ref3,d1,d2,d3,tau_cmd1,tau_cmd2,tau_cmd3,"
    "tau_model1,tau_model2,tau_model3,tau_meas1,tau_meas2,tau_meas3,status1,status2,status3,latency_us,"
    "true_d1,true_d2,true_d3";

void append_csv_row(std::string& out, const CycleRecord& r) {
  auto it = std::back_inserter(out);
  it = fmt::format_to(it, "{},{:.6f},{}", r.cycle, r.t, controller::to_string(r.segment));
  for (const Vec3* v : {&r.ref, &r.d_ref, &r.d, &r.tau_cmd, &r.tau_model, &r.tau_meas})
    for (int i = 0; i < kAxes; ++i) {
      *it++ = ',';
      if (std::isfinite((*v)[i])) it = fmt::format_to(it, "{:.9g}", (*v)[i]);  // none: an empty field
    }
  it = fmt::format_to(it, ",{},{},{},{:.3f}", r.statusword[0], r.statusword[1], r.statusword[2], r.latency_ns * 1e-3);
  for (int i = 0; i < kAxes; ++i) {  // the simulated machine's truth (--bus sim), empty on a real bus
    *it++ = ',';
    if (std::isfinite(r.true_d[i])) it = fmt::format_to(it, "{:.9g}", r.true_d[i]);
  }
  *it++ = '\n';
}

bool RecordChoice::wants(const CycleRecord& r) const noexcept {
  switch (kind) {
    case Kind::All: return true;
    case Kind::Path: return r.segment == Segment::Path;
    case Kind::Every: return r.cycle % every == 0;
  }
  return true;
}

std::string RecordChoice::describe() const {
  switch (kind) {
    case Kind::All: return "all";
    case Kind::Path: return "path";
    case Kind::Every: return fmt::format("every={}", every);
  }
  return "?";
}

std::optional<RecordChoice> parse_record_choice(std::string_view text, std::string& why) {
  RecordChoice c;
  if (text == "all") return c;
  if (text == "path") {
    c.kind = RecordChoice::Kind::Path;
    return c;
  }
  constexpr std::string_view every = "every=";
  if (text.substr(0, every.size()) == every) {
    const std::string_view n = text.substr(every.size());
    std::uint32_t v = 0;
    const bool digits = !n.empty() && n.size() <= 7 && std::all_of(n.begin(), n.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
    if (digits) v = static_cast<std::uint32_t>(std::stoul(std::string(n)));
    if (!digits || v < 1 || v > 1000000) {
      why = "every=N needs a whole number N from 1 to 1000000";
      return std::nullopt;
    }
    c.kind = RecordChoice::Kind::Every;
    c.every = v;
    return c;
  }
  why = "must be all, path or every=N";
  return std::nullopt;
}

struct RecordLogger::Writer {
  io::LineWriter file;
  std::string row;
  explicit Writer(const std::string& path) : file(path) { row.reserve(1024); }
};

RecordLogger::RecordLogger(const std::string& csv_path, std::size_t ring_capacity, bool keep_rows, RecordChoice choice)
    : ring_(ring_capacity),
      path_name_(csv_path),
      choice_(choice),
      keep_rows_(keep_rows),
      writer_(std::make_unique<Writer>(csv_path)),
      path_(std::make_unique<TorqueStats>(Span::Path)),
      motion_(std::make_unique<TorqueStats>(Span::Motion)) {
  writer_->row = run_csv_header;
  writer_->row += '\n';
  if (!writer_->file.append(writer_->row) || !writer_->file.flush()) writer_->file.throw_error();
  if (keep_rows_) rows_.reserve(1 << 16);
  thread_ = std::thread([this] { loop(); });
}

RecordLogger::~RecordLogger() { finish(); }

void RecordLogger::fail(const std::string& text) noexcept {
  if (failed()) return;
  const std::size_t n = std::min(text.size(), error_.size() - 1);
  std::memcpy(error_.data(), text.data(), n);
  error_[n] = '\0';
  failed_.store(true, std::memory_order_release);
}

void RecordLogger::track_moves(std::size_t n) { moves_.assign(n, TorqueStats(Span::Motion)); }

void RecordLogger::drain() {
  CycleRecord r;
  while (ring_.try_pop(r)) {
    ++seen_;
    path_->add(r);
    motion_->add(r);
    if (r.move >= 0 && static_cast<std::size_t>(r.move) < moves_.size()) moves_[static_cast<std::size_t>(r.move)].add(r);
    if (keep_rows_) rows_.push_back(r);
    if (failed() || !choice_.wants(r)) continue;
    writer_->row.clear();
    append_csv_row(writer_->row, r);
    if (writer_->file.append(writer_->row))
      ++written_;
    else
      fail(writer_->file.error_text());
  }
}

void RecordLogger::loop() {
  while (!stop_.load(std::memory_order_acquire)) {
    drain();
    // Rows reach the disk while the robot runs, not only at the end.
    if (!failed() && !writer_->file.flush()) fail(writer_->file.error_text());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  drain();
}

void RecordLogger::finish() noexcept {
  if (thread_.joinable()) {
    stop_.store(true, std::memory_order_release);
    thread_.join();
  }
  if (writer_) {
    const bool ok = writer_->file.close();
    if (!ok && !failed()) fail(writer_->file.error_text());
    if (failed()) written_ = rows_on_disk();
  }
}

// After a write error: the whole rows the file kept (it was cut back to its
// last '\n'), counted from the file itself; a device keeps nothing.
std::uint64_t RecordLogger::rows_on_disk() const noexcept {
  struct stat st{};
  if (::stat(path_name_.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return 0;
  std::FILE* f = std::fopen(path_name_.c_str(), "rb");
  if (!f) return 0;
  std::uint64_t lines = 0;
  char buf[1 << 14];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) lines += static_cast<std::uint64_t>(std::count(buf, buf + n, '\n'));
  std::fclose(f);
  return lines > 0 ? lines - 1 : 0;  // less the header
}

std::size_t RecordLogger::typical_row_bytes() {
  CycleRecord r;
  r.cycle = 123456;
  r.t = 12.345678;
  r.segment = Segment::Path;
  for (Vec3* v : {&r.ref, &r.d_ref, &r.d, &r.tau_cmd, &r.tau_model, &r.tau_meas}) *v = Vec3(-0.123456789, 0.123456789, -0.98765432);
  r.statusword = {0x1237, 0x1237, 0x1237};
  r.latency_ns = 54321;
  std::string s;
  append_csv_row(s, r);
  return s.size();
}

}  // namespace lindelta::run
