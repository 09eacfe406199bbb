// `lindelta_ctrl plan`: sample a path, evaluate the model at each sample, write
// the torque record (CSV) and summarize it. Set-up/offline path: may allocate.
#pragma once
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

// Samples t = k / rate for k = 0 … ⌊duration·rate⌋ (duration inclusive).
// Returns the first failing sample, or nullopt with `out` filled.
std::optional<PlanError> plan_path(const Robot& robot, const Trajectory& path, double rate,
                                   double duration, std::vector<TorqueSample>& out);

// The CSV header of the plan record (SI units, one row per sample).
extern const char* const plan_csv_header;
// Writes header + rows with 17 significant digits; throws std::runtime_error naming the file.
void write_plan_csv(const std::string& file, const std::vector<TorqueSample>& samples);

struct PlanSummary {
  Vec3 peak_tau = Vec3::Zero();  // max |τ_i|
  // Share of each term in Σ_t (|M d̈| + |c| + |G|), per motor.
  Vec3 share_inertia = Vec3::Zero(), share_velocity = Vec3::Zero(), share_gravity = Vec3::Zero();
};
PlanSummary summarize(const std::vector<TorqueSample>& samples);
std::string format_summary(const PlanSummary& s);

}  // namespace lindelta
