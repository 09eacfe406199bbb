// Identification of the dynamic parameters (model/regressor.hpp) from run logs:
// stack τ = Y(d, ḋ, d̈) θ over every filtered sample, check what the runs
// excite (base_parameters.hpp), and solve a weighted least squares with the
// physical bounds (masses and inertias positive, friction non-negative).
// Weights: 1/σ_i per motor, σ_i the residual RMS of an unweighted first fit.
// Offline code: allocates, throws IdentifyError with one line naming why.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "lindelta/identify/base_parameters.hpp"
#include "lindelta/identify/observations.hpp"
#include "lindelta/identify/run_log.hpp"
#include "lindelta/model/regressor.hpp"
#include "lindelta/model/robot.hpp"

namespace lindelta::identify {

struct IdentifyOptions {
  FilterOptions filter;
  // Fit only the payload (after a gripper change); every other parameter stays the model's.
  bool payload_only = false;
  // [kg] the payload of every run; default: what each run's report names, else the model's.
  std::optional<double> payload;
  double tolerance = 1e-3;  // a direction is not excited below this share of the strongest (base_parameters)
};

struct Estimate {
  int index = 0;      // into DynParams (0: the platform without its payload)
  std::string name;   // "m_p", "m_s1", …, "F_v3"; "payload" for --payload-only
  std::string unit;
  double prior = 0, value = 0, stddev = 0;
  double rel_stddev = 0;  // stddev / |value| (∞ for a zero value)
  bool at_bound = false;  // held at its physical bound (0 for friction)
};

struct Identification {
  Robot robot;                      // the model with the identified values
  std::vector<Estimate> estimates;  // the fitted parameters, in θ order
  BaseParameters base;              // of the stacked regressor, prior-scaled
  std::size_t samples = 0;          // filtered samples used (three rows each)
  Vec3 sigma = Vec3::Zero();        // per motor, residual RMS of the unweighted fit (the weights' 1/σ)
  Vec3 rms_model = Vec3::Zero();    // per motor, RMS of filtered measured − model torque
  Vec3 rms_identified = Vec3::Zero();  // the same with the identified parameters
  std::vector<double> run_payloads;    // [kg] per run, as used
};

// The expected magnitude of each parameter (the model's, or a typical one
// where the model has zero): the column scaling of the regressor.
DynParams prior_scale(const Robot& model) noexcept;

// Names of θ's entries as identification reports them: "m_p" for the platform
// (the payload of each run is known and taken out), then the regressor's.
std::vector<std::string> estimate_names();

Identification fit(const Robot& model, const std::vector<RunLog>& logs, const IdentifyOptions& opt);

// The prior-scaled regressor of samples on a robot, stacked (3 rows each), and
// its base parameters: for judging a planned trajectory before running it.
BaseParameters excitation_of(const Robot& model, const std::vector<Observation>& samples, double tolerance = 1e-3);

}  // namespace lindelta::identify
