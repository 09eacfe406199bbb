// What a set of poses can identify of the error model (error_model.hpp), from
// the SVD and QR of the scaled identification Jacobian J S (rows: poses ×
// coordinates, columns: the 30 geometry parameters, and the device frame's 6
// with --frame external; S = param_scale):
//   - the structure: on a rich set of poses spread over the workspace, which
//     parameters are identifiable alone, and how the others combine (a QR
//     taking the columns in a preferred order writes each identifiable
//     number as θ_k + Σ β θ_j: e.g. f0_1x − b_1x − 0.616 home_1);
//   - these poses: the rank of their J S within that structure; a direction
//     the structure can identify but these poses cannot (singular value below
//     `tolerance` × the largest) is "not from these poses";
//   - the condition number and the smallest singular value over the
//     identifiable directions (what a pose design maximises).
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "lindelta/calibrate/error_model.hpp"

namespace lindelta::calibrate {

struct Combination {
  int base = -1;                                  // the parameter it is written on
  std::vector<std::pair<int, double>> dependent;  // value = θ_base + Σ β θ_j
  std::string text() const;                       // "f0_1x − b_1x − 0.6157 home_1"
};

struct Identifiability {
  int parameters = 0;        // 30, or 36 with the device frame
  int structural_rank = 0;   // what well spread poses identify (18)
  int rank = 0;              // what these poses identify
  double condition = 0;      // σ_max / σ_min over the `rank` directions
  double sigma_min = 0, sigma_max = 0;  // [mm of position per mm or mrad of parameter]
  std::vector<int> alone;                  // identifiable alone (at these poses)
  std::vector<Combination> combinations;   // the structure's combinations
  bool frame_with_robot = false;           // the device frame only with the robot's own pose
  std::vector<std::string> not_excited;    // each direction these poses miss, by its largest parameters
  Eigen::MatrixXd basis;  // θ-directions (36 rows, scaled back) the fit may move along: `rank` columns
};

// J: the identification Jacobian of the poses (design_jacobian; unscaled, 30 columns,
// or 36 with the frame), at the nominal geometry.
Identifiability analyse(const ErrorModel& model, const Eigen::MatrixXd& J, bool with_frame, double tolerance = 1e-3);

// The identification Jacobian (unscaled) of poses `P` alone, without
// measurements: each pose taken as measured where the model puts it (through
// the model's frame0).
Eigen::MatrixXd design_jacobian(const ErrorModel& model, const std::vector<Vec3>& P, bool with_frame);

}  // namespace lindelta::calibrate
