#include "csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "lindelta/calibrate/error.hpp"
#include "lindelta/config/number_text.hpp"

namespace lindelta::calibrate::csv {
namespace {

constexpr std::size_t kMaxBytes = 64u << 20;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> f;
  for (std::size_t start = 0;;) {
    const std::size_t c = line.find(',', start);
    f.push_back(trim(line.substr(start, c == std::string_view::npos ? std::string_view::npos : c - start)));
    if (c == std::string_view::npos) return f;
    start = c + 1;
  }
}

}  // namespace

int Table::column(const char* name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) return -1;
  if (std::find(it + 1, header.end(), name) != header.end())
    throw CalibrateError(fmt::format("{}:1: column {} appears twice in the header", path, name));
  return static_cast<int>(it - header.begin());
}

double Table::number(const Row& row, int c, const char* name) const {
  const std::string_view s = row.fields[static_cast<std::size_t>(c)];
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size())
    throw CalibrateError(fmt::format("{}:{}: {} is not a number ({})", path, row.line, name, quote_input(s)));
  if (!std::isfinite(v))
    throw CalibrateError(fmt::format("{}:{}: {} is not a finite number ({})", path, row.line, name, quote_input(s)));
  return v;
}

Table parse(std::string_view text, const std::string& path, const char* what) {
  Table t;
  t.path = path;
  if (text.find('\0') != std::string_view::npos)
    throw CalibrateError(fmt::format("{}: contains a NUL byte: not a CSV text file", path));
  std::size_t pos = 0;
  int line_no = 0;
  bool header = true;
  while (pos < text.size()) {
    std::size_t e = text.find('\n', pos);
    if (e == std::string_view::npos) e = text.size();
    const std::string_view line = text.substr(pos, e - pos);
    pos = e + 1;
    ++line_no;
    if (header) {
      if (trim(line).empty()) break;
      t.header = split(line);
      header = false;
      continue;
    }
    if (trim(line).empty()) continue;
    Table::Row r{line_no, split(line)};
    if (r.fields.size() != t.header.size())
      throw CalibrateError(fmt::format("{}:{}: {} fields, the header has {}", path, line_no, r.fields.size(), t.header.size()));
    t.rows.push_back(std::move(r));
  }
  if (header) throw CalibrateError(fmt::format("{}: empty: no header line ({})", path, what));
  return t;
}

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CalibrateError(fmt::format("{}: cannot read ({})", path, std::strerror(errno)));
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  if (text.size() > kMaxBytes)
    throw CalibrateError(fmt::format("{}: larger than {} MB: not a file of measurements or poses", path, kMaxBytes >> 20));
  return text;
}

}  // namespace lindelta::calibrate::csv
