#include "lindelta/trajectory/plan.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <stdexcept>

#include "lindelta/io/line_writer.hpp"
#include "lindelta/io/write_error.hpp"

namespace lindelta {

std::string PlanError::message() const {
  if (chain >= 0) return fmt::format("t = {:.6g} s, chain {}: {}", t, chain + 1, to_string(status));
  return fmt::format("t = {:.6g} s: {}", t, to_string(status));
}

std::optional<PlanError> plan_path(const Robot& robot, const Trajectory& path, double rate, double duration,
                                   const std::function<bool(const TorqueSample&)>& sink) {
  if (!(rate > 0) || !std::isfinite(rate)) throw std::invalid_argument(fmt::format("rate must be > 0 Hz (got {:.6g})", rate));
  if (!(duration >= 0) || !std::isfinite(duration))
    throw std::invalid_argument(fmt::format("duration must be >= 0 s (got {:.6g})", duration));
  const double count = std::floor(duration * rate + 1e-9);
  if (!(count < max_plan_samples))
    throw std::invalid_argument(fmt::format("{:.6g} s at {:.6g} Hz is {:.3g} samples: more than {:.0e}", duration,
                                            rate, count + 1, max_plan_samples));
  const auto n = static_cast<std::int64_t>(count);
  Data data;
  TorqueSample s;
  for (std::int64_t k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / rate;
    const Status st = evaluate(robot, data, path.sample(t), s);
    if (st != Status::Ok) return PlanError{t, data.chain, st};
    if (!sink(s)) break;
  }
  return std::nullopt;
}

std::optional<PlanError> plan_path(const Robot& robot, const Trajectory& path, double rate,
                                   double duration, std::vector<TorqueSample>& out) {
  out.clear();
  return plan_path(robot, path, rate, duration, [&out](const TorqueSample& s) {
    out.push_back(s);
    return true;
  });
}

const char* const plan_csv_header =
    "t,x,y,z,d1,d2,d3,dd1,dd2,dd3,ddd1,ddd2,ddd3,tau1,tau2,tau3,"
    "tau_inertia1,tau_inertia2,tau_inertia3,tau_velocity1,tau_velocity2,tau_velocity3,"
    "tau_gravity1,tau_gravity2,tau_gravity3";

void append_plan_row(std::string& out, const TorqueSample& s) {
  auto it = std::back_inserter(out);
  it = fmt::format_to(it, "{:.17g}", s.ref.t);
  for (const Vec3* v : {&s.ref.p, &s.d, &s.d_dot, &s.d_ddot, &s.tau, &s.tau_inertia, &s.tau_velocity, &s.tau_gravity})
    it = fmt::format_to(it, ",{:.17g},{:.17g},{:.17g}", (*v)[0], (*v)[1], (*v)[2]);
  out += '\n';
}

namespace {

// Where the rows go until they are whole: FILE.tmp for a regular file.
struct PlanFile {
  std::string file, target;
  bool direct;
  explicit PlanFile(const std::string& f) : target(f) {
    struct stat st{};
    direct = ::stat(f.c_str(), &st) == 0 && !S_ISREG(st.st_mode);
    file = direct ? f : f + ".tmp";
  }
  void commit() const {
    if (!direct && std::rename(file.c_str(), target.c_str()) != 0) {
      const int e = errno;
      std::remove(file.c_str());
      throw io::WriteError(target, e);
    }
  }
  void discard() const {
    if (!direct) std::remove(file.c_str());
  }
};

// Runs `fill(writer, row)` and commits the file, or removes it and throws.
template <typename Fill>
void write_rows(const PlanFile& pf, Fill fill) {
  std::optional<io::LineWriter> w;
  try {
    w.emplace(pf.file);
  } catch (const io::WriteError& e) {
    throw io::WriteError(pf.target, e.error_number(), e.reason());
  }
  std::string row;
  row.reserve(1024);
  row = plan_csv_header;
  row += '\n';
  w->append(row);
  bool keep = false;
  try {
    keep = fill(*w, row);
  } catch (...) {  // e.g. a sample count refused, or out of memory: no header-only FILE.tmp left
    w->close();
    pf.discard();
    throw;
  }
  const bool ok = w->close();
  if (!ok) {
    pf.discard();
    throw io::WriteError(pf.target, w->error_number());
  }
  if (!keep) {
    pf.discard();
    return;
  }
  pf.commit();
}

}  // namespace

PlanWritten write_plan(const Robot& robot, const Trajectory& path, double rate, double duration,
                       const std::string& file, const std::atomic<bool>* cancel) {
  PlanWritten res;
  PlanSummarizer sum;
  const PlanFile pf(file);
  write_rows(pf, [&](io::LineWriter& w, std::string& row) {
    res.error = plan_path(robot, path, rate, duration, [&](const TorqueSample& s) {
      if (cancel && cancel->load(std::memory_order_relaxed)) {
        res.cancelled = true;
        return false;
      }
      row.clear();
      append_plan_row(row, s);
      sum.add(s);
      return w.append(row);  // stop at the first write error
    });
    return !res.error && !res.cancelled;
  });
  res.samples = sum.samples();
  res.summary = sum.result();
  return res;
}

void write_plan_csv(const std::string& file, const std::vector<TorqueSample>& samples) {
  write_rows(PlanFile(file), [&](io::LineWriter& w, std::string& row) {
    for (const TorqueSample& s : samples) {
      row.clear();
      append_plan_row(row, s);
      if (!w.append(row)) break;
    }
    return true;
  });
}

void PlanSummarizer::add(const TorqueSample& s) noexcept {
  peak_ = peak_.cwiseMax(s.tau.cwiseAbs());
  in_ += s.tau_inertia.cwiseAbs();
  vel_ += s.tau_velocity.cwiseAbs();
  grav_ += s.tau_gravity.cwiseAbs();
  ++n_;
}

PlanSummary PlanSummarizer::result() const noexcept {
  PlanSummary sum;
  sum.peak_tau = peak_;
  const Vec3 total = (in_ + vel_ + grav_).cwiseMax(1e-300);
  sum.share_inertia = in_.cwiseQuotient(total);
  sum.share_velocity = vel_.cwiseQuotient(total);
  sum.share_gravity = grav_.cwiseQuotient(total);
  return sum;
}

PlanSummary summarize(const std::vector<TorqueSample>& samples) {
  PlanSummarizer s;
  for (const TorqueSample& x : samples) s.add(x);
  return s.result();
}

std::string format_summary(const PlanSummary& s) {
  std::string text = "motor  peak|tau| [N·m]  inertia  velocity  gravity\n";
  for (int i = 0; i < 3; ++i)
    text += fmt::format("{:>5}  {:>14.4f}  {:>6.1f}%  {:>7.1f}%  {:>6.1f}%\n", i + 1, s.peak_tau[i],
                        100 * s.share_inertia[i], 100 * s.share_velocity[i], 100 * s.share_gravity[i]);
  return text;
}

}  // namespace lindelta
