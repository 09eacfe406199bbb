// From a run log to joint states: per contiguous stretch of motion, the
// positions low-pass filtered forward and backward (no phase lag, at
// state_cutoff_hz: high enough to keep the drive loop's real motion), velocities
// and accelerations by central differences of the filtered positions, beside
// the measured torque as logged. Identification then filters the regressor
// and the torque alike (parallel filtering, identify.hpp), drops the filter's
// edges and keeps every `stride`-th sample.
//
// Timing: a row's torque is the drive's mean over the period before the row's
// instant (run/cycle.hpp), so each torque is paired with the state
// `torque_lag` periods earlier (0.5: the middle of that period).
#pragma once
#include <vector>

#include "lindelta/identify/run_log.hpp"
#include "lindelta/model/types.hpp"

namespace lindelta::identify {

struct FilterOptions {
  double state_cutoff_hz = 100.0;  // Butterworth cut-off for the positions (then differentiated)
  double cutoff_hz = 20.0;  // the parallel filter of regressor and torque (identify.hpp)
  int order = 4;
  // Keep every stride-th filtered sample; 0: rate / (2 cutoff), so that the
  // kept samples' noise is nearly independent and the standard deviations honest.
  int stride = 0;
  double torque_lag = 0.5;  // [periods] the torque describes the state this much earlier
  double edge = 0.1;        // [s] dropped at both ends of each stretch (filter transients)
};

struct Observation {
  double t = 0;  // [s]
  Vec3 d = Vec3::Zero(), d_dot = Vec3::Zero(), d_ddot = Vec3::Zero();
  Vec3 tau = Vec3::Zero();  // measured, unfiltered
};

// One stretch of motion rows with consecutive cycle numbers, every row.
using Stretch = std::vector<Observation>;

// The stretches long enough for the filter and its edges (shorter ones are
// left out); IdentifyError if there is none.
std::vector<Stretch> motion_states(const RunLog& log, const FilterOptions& opt);

// The stride in rows at the log's rate (opt.stride, or its automatic value).
std::size_t stride_rows(const FilterOptions& opt, double period) noexcept;

// Rows dropped at each end of a stretch: opt.edge at the log's rate.
std::size_t edge_rows(const FilterOptions& opt, double period) noexcept;

}  // namespace lindelta::identify
