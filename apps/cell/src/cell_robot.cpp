// The `robot` method: what the operator page needs to draw the robot and its
// workspace. Sections of the workspace (every pose a jog may reach:
// in_jog_workspace) on a grid,
// computed once on the cell thread at the first call and kept.
#include <fmt/format.h>

#include "cell_impl.hpp"
#include "jog.hpp"
#include "lindelta/io/json_escape.hpp"
#include "lindelta/model/data.hpp"

namespace lindelta::cell {

namespace {

constexpr double kStep = 0.01;    // [m] grid of the sections
constexpr double kReach = 0.6;    // [m] |x|, |y| searched
constexpr int kTopLevels = 5;     // horizontal sections across the workspace's height

// One row of a section: the reachable intervals [lo, hi] of u along the row.
std::string row_json(double v, const auto& inside) {
  std::string out = fmt::format("[{}", num(v));
  bool in = false;
  double lo = 0;
  const int n = static_cast<int>(2 * kReach / kStep);
  for (int i = 0; i <= n + 1; ++i) {
    const double u = -kReach + i * kStep;
    const bool ok = i <= n && inside(u);
    if (ok && !in) lo = u;
    if (!ok && in) fmt::format_to(std::back_inserter(out), ",[{},{}]", num(lo), num(u - kStep));
    in = ok;
  }
  return out + "]";
}

}  // namespace

std::string Cell::Impl::robot_json() {
  if (!robot_cache.empty()) return robot_cache;
  Data data;
  std::string rails, side, top;
  for (std::size_t i = 0; i < 3; ++i) {
    const Chain& c = robot.chain[i];
    fmt::format_to(std::back_inserter(rails), R"({}{{"from":{},"to":{},"link":{}}})", i ? "," : "",
                   vec_json(c.f0 + c.s * c.d_min), vec_json(c.f0 + c.s * c.d_max), num(c.l));
  }
  // The side section (y = 0), rows of constant z: it also bounds the height searched by the top sections.
  double z_lo = 0, z_hi = -2;
  for (double z = -2.0; z <= 0.0; z += kStep) {
    const std::string row = row_json(z, [&](double x) { return in_jog_workspace(robot, data, Vec3(x, 0, z)); });
    if (row.find('[', 1) == std::string::npos) continue;
    z_lo = std::min(z_lo, z), z_hi = std::max(z_hi, z);
    side += (side.empty() ? "" : ",") + row;
  }
  for (int k = 0; k < kTopLevels && z_hi > z_lo; ++k) {
    const double z = z_lo + (z_hi - z_lo) * (k + 0.5) / kTopLevels;
    std::string rows;
    for (double y = -kReach; y <= kReach; y += kStep) {
      const std::string row = row_json(y, [&](double x) { return in_jog_workspace(robot, data, Vec3(x, y, z)); });
      if (row.find('[', 1) != std::string::npos) rows += (rows.empty() ? "" : ",") + row;
    }
    fmt::format_to(std::back_inserter(top), R"({}{{"z":{},"rows":[{}]}})", k ? "," : "", num(z), rows);
  }
  robot_cache = fmt::format(R"({{"name":"{}","rails":[{}],"step":{},"side":{{"y":0,"rows":[{}]}},"top":[{}]}})", io::json_escape(robot.name),
                            rails, num(kStep), side, top);
  return robot_cache;
}

}  // namespace lindelta::cell
