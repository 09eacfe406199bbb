#include "lindelta/calibrate/holds.hpp"

#include <fmt/format.h>

#include "csv.hpp"
#include "lindelta/calibrate/error.hpp"

namespace lindelta::calibrate {
namespace {

// run.csv's "segment" column (logs before it was renamed call it "phase").
constexpr const char* kColumns[8] = {"t", "segment", "x_ref", "y_ref", "z_ref", "d1", "d2", "d3"};

// A stretch of still reference: its rows [first, last).
struct Stretch {
  std::size_t first = 0, last = 0;
};

}  // namespace

std::vector<Hold> read_holds(const std::string& run_csv, double min_hold) {
  const std::string text = csv::read(run_csv);
  const csv::Table t = csv::parse(text, run_csv, "a run.csv of lindelta_ctrl run");
  int col[8];
  for (int k = 0; k < 8; ++k)
    if ((col[k] = t.column(kColumns[k])) < 0 && !(k == 1 && (col[k] = t.column("phase")) >= 0))
      throw CalibrateError(fmt::format("{}:1: no column {} (a run.csv of lindelta_ctrl run has it)", run_csv, kColumns[k]));
  struct Row {
    double t;
    Vec3 ref, d;
  };
  std::vector<Row> rows;
  for (const csv::Table::Row& r : t.rows) {
    if (r.fields[static_cast<std::size_t>(col[1])] != "path") continue;
    Row x;
    x.t = t.number(r, col[0], kColumns[0]);
    for (int k = 0; k < 3; ++k) {
      x.ref[k] = t.number(r, col[2 + k], kColumns[2 + k]);
      x.d[k] = t.number(r, col[5 + k], kColumns[5 + k]);
    }
    rows.push_back(x);
  }
  std::vector<Hold> holds;
  for (std::size_t a = 0; a < rows.size();) {
    std::size_t b = a + 1;
    while (b < rows.size() && (rows[b].ref - rows[a].ref).norm() < 1e-9) ++b;
    if (rows[b - 1].t - rows[a].t >= min_hold) {
      Hold h;
      h.ref = rows[a].ref;
      h.t0 = rows[a].t;
      h.t1 = rows[b - 1].t;
      const double mid = 0.5 * (h.t0 + h.t1);
      for (std::size_t k = a; k < b; ++k)
        if (rows[k].t >= mid) h.d += rows[k].d, ++h.rows;
      h.d /= h.rows;
      holds.push_back(h);
    }
    a = b;
  }
  if (holds.empty())
    throw CalibrateError(fmt::format("{}: no hold of {} s or more on the path: not a calibration run, or recorded too sparsely "
                                     "(run --record all or path)", run_csv, min_hold));
  return holds;
}

std::string holds_csv(const std::vector<Hold>& holds, const Vec3& home) {
  std::string out = "pose,x_ref,y_ref,z_ref,d1,d2,d3,home1,home2,home3\n";
  for (std::size_t k = 0; k < holds.size(); ++k) {
    const Hold& h = holds[k];
    out += fmt::format("{},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9g},{:.9g},{:.9g}\n", k + 1, h.ref.x(), h.ref.y(),
                       h.ref.z(), h.d.x(), h.d.y(), h.d.z(), home.x(), home.y(), home.z());
  }
  return out;
}

}  // namespace lindelta::calibrate
