// Where to measure (docs/calibration.md): poses spread through the workspace
// and chosen for identifiability, or drawn uniformly over it for validation.
// The workspace here is every platform position whose sliders stay `travel`
// inside their rails and whose singularity margins stay `singular` above the
// robot's limits (the nominal model's: the machine differs by millimetres).
#pragma once
#include <string>
#include <vector>

#include "lindelta/config/load.hpp"
#include "lindelta/model/robot.hpp"

namespace lindelta::calibrate {

struct WorkspaceMargins {
  double travel = 0.03;    // [m] from each end of a rail
  double singular = 0.05;  // above min_transmission and min_det_Jx
};

bool in_workspace(const Robot& robot, const Vec3& P, const WorkspaceMargins& margins = {});
// `n` positions uniform over the workspace (rejection from its bounding box).
std::vector<Vec3> workspace_sample(const Robot& robot, int n, unsigned seed, const WorkspaceMargins& margins = {});

struct PoseDesign {
  std::vector<Vec3> poses;         // in the order to visit them (a short tour)
  double sigma_min = 0, condition = 0;                // of the design's identification Jacobian
  double sigma_min_random = 0, condition_random = 0;  // of as many uniform poses, for comparison
  double spacing = 0;              // [m] no two poses closer than this
};

// `n` poses maximising the smallest singular value of the scaled
// identification Jacobian over its identifiable directions (with the device
// frame's 6 when `with_frame`): D-optimal greedy seeding, then exchanges that
// raise σ_min, among candidates uniform over the workspace, no two closer than
// the spacing a uniform grid of n would have. Throws CalibrateError.
PoseDesign design_poses(const Setup& setup, int n, bool with_frame = true, unsigned seed = 1);
// `n` uniform poses over the workspace, tour-ordered (validation).
PoseDesign uniform_poses(const Setup& setup, int n, unsigned seed = 1, bool with_frame = true);

// POSES.csv: header x,y,z [m], one pose a row (more columns ignored).
std::string poses_csv(const std::vector<Vec3>& poses);
std::vector<Vec3> read_poses(const std::string& path);

// Visits `poses` from the first in a short order (nearest neighbour, then 2-opt).
std::vector<Vec3> tour(std::vector<Vec3> poses);

}  // namespace lindelta::calibrate
