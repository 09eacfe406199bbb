#include "lindelta/calibrate/measurements.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "csv.hpp"
#include "lindelta/calibrate/error.hpp"
#include "lindelta/config/number_text.hpp"

namespace lindelta::calibrate {
namespace {

constexpr const char* kRequired[6] = {"d1", "d2", "d3", "x", "y", "z"};
constexpr const char* kExact[3] = {"x_exact", "y_exact", "z_exact"};
constexpr const char* kHome[3] = {"home1", "home2", "home3"};

// Three columns that come together or not at all.
bool triple(const csv::Table& t, const char* const (&names)[3], int (&col)[3]) {
  int found = 0;
  for (int k = 0; k < 3; ++k) found += (col[k] = t.column(names[k])) >= 0;
  if (found != 0 && found != 3)
    throw CalibrateError(fmt::format("{}:1: columns {}, {}, {} go together: the header has only some of them", t.path,
                                     names[0], names[1], names[2]));
  return found == 3;
}

}  // namespace

MeasurementFile parse_measurements(std::string_view text, const std::string& path, const Vec3& config_home) {
  const csv::Table t = csv::parse(text, path, "MEAS.csv starts with the header d1,d2,d3,x,y,z");
  MeasurementFile file;
  file.path = path;
  int col[6];
  std::vector<std::string> missing;
  for (int k = 0; k < 6; ++k)
    if ((col[k] = t.column(kRequired[k])) < 0) missing.emplace_back(kRequired[k]);
  if (!missing.empty())
    throw CalibrateError(fmt::format("{}:1: no column{} {}: the header must name d1,d2,d3,x,y,z (got {})", path,
                                     missing.size() > 1 ? "s" : "", fmt::join(missing, ", "),
                                     quote_input(fmt::format("{}", fmt::join(t.header, ",")), 60)));
  int exact[3], home[3];
  file.has_exact = triple(t, kExact, exact);
  file.has_home = triple(t, kHome, home);
  for (const csv::Table::Row& row : t.rows) {
    Measurement m;
    m.line = row.line;
    for (int k = 0; k < 3; ++k) {
      const double h = file.has_home ? t.number(row, home[k], kHome[k]) : config_home[k];
      m.rho[k] = t.number(row, col[k], kRequired[k]) - h;
      m.m[k] = t.number(row, col[3 + k], kRequired[3 + k]);
    }
    if (file.has_exact)
      m.exact = Vec3(t.number(row, exact[0], kExact[0]), t.number(row, exact[1], kExact[1]), t.number(row, exact[2], kExact[2]));
    file.rows.push_back(m);
  }
  if (file.rows.empty()) throw CalibrateError(fmt::format("{}: a header but no measured pose", path));
  return file;
}

MeasurementFile read_measurements(const std::string& path, const Vec3& config_home) {
  const std::string text = csv::read(path);
  return parse_measurements(text, path, config_home);
}

std::string where(const std::vector<MeasurementFile>& files, const Measurement& m) {
  return fmt::format("{}:{}", files[static_cast<std::size_t>(m.file)].path, m.line);
}

}  // namespace lindelta::calibrate
