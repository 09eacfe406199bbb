// `lindelta_ctrl plan`: sample a path, evaluate the model at each sample, write
// the torque record (CSV) and summarize it. Set-up/offline path. The samples
// stream to the file as they are computed: memory does not grow with
// duration × rate.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lindelta/model/robot.hpp"
#include "lindelta/trajectory/torque_sample.hpp"
#include "lindelta/trajectory/trajectory.hpp"

namespace lindelta {

struct PlanError {
  double t = 0;
  int chain = -1;
  Status status = Status::Ok;
  std::string message() const;  // "t = 0.412 s, chain 2: outside rail travel"
};

// Samples t = k / rate for k = 0 … ⌊duration·rate⌋ (duration inclusive), one
// at a time, handing each to `sink` (which returns false to stop early).
// Returns the first failing sample. Throws std::invalid_argument for a rate
// or duration that is not finite and > 0 (≥ 0), or more than max_plan_samples.
inline constexpr double max_plan_samples = 1e10;
std::optional<PlanError> plan_path(const Robot& robot, const Trajectory& path, double rate, double duration,
                                   const std::function<bool(const TorqueSample&)>& sink);
// The same, collected (for short paths and tests).
std::optional<PlanError> plan_path(const Robot& robot, const Trajectory& path, double rate,
                                   double duration, std::vector<TorqueSample>& out);

struct PlanSummary {
  Vec3 peak_tau = Vec3::Zero();  // max |τ_i|
  // Share of each term in Σ_t (|M d̈| + |c| + |G|), per motor.
  Vec3 share_inertia = Vec3::Zero(), share_velocity = Vec3::Zero(), share_gravity = Vec3::Zero();
};

// The summary as the samples go by.
class PlanSummarizer {
 public:
  void add(const TorqueSample& s) noexcept;
  PlanSummary result() const noexcept;
  std::uint64_t samples() const noexcept { return n_; }

 private:
  Vec3 peak_ = Vec3::Zero(), in_ = Vec3::Zero(), vel_ = Vec3::Zero(), grav_ = Vec3::Zero();
  std::uint64_t n_ = 0;
};
PlanSummary summarize(const std::vector<TorqueSample>& samples);
std::string format_summary(const PlanSummary& s);

// The CSV header of the plan record (SI units, one row per sample), and one
// row (17 significant digits, '\n' ended) appended to `out`.
extern const char* const plan_csv_header;
void append_plan_row(std::string& out, const TorqueSample& s);

struct PlanWritten {
  std::uint64_t samples = 0;
  PlanSummary summary;
  std::optional<PlanError> error;  // the sample that failed; then no file is left
  bool cancelled = false;          // `cancel` was set before the end; then no file is left
};
// Samples the path straight into `file` (a regular file is written as FILE.tmp
// and renamed when whole; a device such as /dev/full is written directly).
// Throws io::WriteError naming the file (disk full, I/O error, a FIFO). Once
// `cancel` is set (a signal handler's flag, checked every sample) it stops.
// A failed sample, a cancel or any exception leaves no FILE.tmp behind.
PlanWritten write_plan(const Robot& robot, const Trajectory& path, double rate, double duration,
                       const std::string& file, const std::atomic<bool>* cancel = nullptr);
// Writes already collected samples the same way.
void write_plan_csv(const std::string& file, const std::vector<TorqueSample>& samples);

}  // namespace lindelta
